;;; navigation.clp -- basic navigation tasks (BNT): visit the task's waypoints in order.
;;; For every strategy, a SELECTED goal of a BNT task is expanded here (before the
;;; planner or the rules-only expansion would take it): a plan of move_base_safe to each
;;; OPEN waypoint's place and align_base to its heading and pause, from where the robot
;;; is believed to be. The actions run through the same generic precondition checks,
;;; skill requests and effects as any plan; a failed action fails the goal, and the
;;; strategy's recovery (retry, replan) applies, the new expansion starting at the first
;;; waypoint still OPEN. Ordered visits are not a STRIPS goal Fast Downward can take, so
;;; the sequence is built here; each action is still checked against the PDDL model.
;;;
;;; Bounded work: a plan holds at most ?*NAV-WINDOW* waypoints not yet visited; each
;;; visit appends the next OPEN waypoint (nav-plan-ahead), so the open plan actions, and
;;; with them the precondition facts kept up to date per belief change, stay few however
;;; long the task. Every join below is an equality on one slot (index, planned-by, id),
;;; which CLIPS answers from its hashed memories: the work per waypoint is constant and
;;; a BNT costs time linear in its number of waypoints.

(defglobal
  ?*NAV-WINDOW* = 8)

(deffunction nav-later-waypoint
  "Sort order of task-waypoint facts: TRUE when ?a comes after ?b (by index)."
  (?a ?b)
  (> (fact-slot-value ?a index) (fact-slot-value ?b index)))

;;; Appends to plan ?p (goal ?g, after order ?order) the drive from ?from to waypoint ?w
;;; (if it is elsewhere) and the align_base there, marks ?w planned by that align_base,
;;; and returns the last order used.
(deffunction nav-plan-waypoint
  "Append the drive to waypoint ?w and its align_base to plan ?p; the last order used."
  (?p ?g ?order ?from ?w)
  (bind ?r (robot-name))
  (bind ?gr (gripper-name))
  (bind ?place (fact-slot-value ?w place))
  (if (neq ?from ?place) then
    (bind ?order (+ ?order 1))
    (plan-add ?p ?g ?order move_base_safe ?from ?place ?r ?gr))
  (bind ?order (+ ?order 1))
  (bind ?align (plan-add ?p ?g ?order align_base ?place (fact-slot-value ?w heading)
                         (fact-slot-value ?w pause) ?r ?gr))
  (modify ?w (planned-by ?align))
  ?order)

;;; At most ?*NAV-WINDOW* waypoints go into the plan here; nav-plan-ahead appends the others.
(defrule nav-expand-waypoints
  "A SELECTED goal of a BNT task: plan move_base_safe and align_base through the OPEN waypoints."
  (declare (salience ?*SALIENCE-EXPAND-CORE*))
  (task (kind BNT) (state RUNNING))
  ?g <- (goal (id ?id) (mode SELECTED))
  (exists (task-waypoint (state OPEN)))
  =>
  (bind ?p (next-id))
  (assert (plan (id ?p) (goal-id ?id)))
  (bind ?from (robot-location))
  (bind ?open (sort nav-later-waypoint
                    (find-all-facts ((?w task-waypoint)) (eq ?w:state OPEN))))
  (bind ?order 0)
  (bind ?planned 0)
  (foreach ?w ?open
    (if (>= ?planned ?*NAV-WINDOW*) then (break))
    (bind ?place (fact-slot-value ?w place))
    (bind ?order (nav-plan-waypoint ?p ?id ?order ?from ?w))
    (bind ?from ?place)
    (bind ?planned (+ ?planned 1)))
  (do-for-all-facts ((?h nav-horizon)) TRUE (retract ?h))
  (if (> (length$ ?open) ?planned) then
    (bind ?first (fact-slot-value (nth$ 1 ?open) index))
    (assert (nav-horizon (plan-id ?p) (goal-id ?id) (trigger ?first)
                         (next (+ ?first ?planned)) (from ?from) (order ?order))))
  (modify ?g (mode EXPANDED)))

(defrule nav-plan-ahead
  "A waypoint of a long BNT plan was visited: append the next OPEN waypoint to the plan."
  (declare (salience ?*SALIENCE-MONITOR*))
  ?h <- (nav-horizon (plan-id ?p) (goal-id ?g) (trigger ?t) (next ?k) (from ?from)
                     (order ?order))
  (task-waypoint (index ?t) (state VISITED))
  ?w <- (task-waypoint (index ?k) (state OPEN))
  =>
  (bind ?place (fact-slot-value ?w place))
  (bind ?last (nav-plan-waypoint ?p ?g ?order ?from ?w))
  (modify ?h (trigger (+ ?t 1)) (next (+ ?k 1)) (from ?place) (order ?last)))

(defrule nav-waypoint-visited
  "The align_base planned for an OPEN waypoint reached FINAL: the waypoint is VISITED."
  (declare (salience ?*SALIENCE-MONITOR*))
  ?w <- (task-waypoint (state OPEN) (planned-by ?pa&~nil))
  (plan-action (id ?pa) (state FINAL))
  =>
  (modify ?w (state VISITED) (visited-by ?pa)))
