;;; navigation.clp -- basic navigation tasks (BNT): visit the task's waypoints in order.
;;; For every strategy, a SELECTED goal of a BNT task is expanded here (before the
;;; planner or the rules-only expansion would take it): a plan of move_base_safe to each
;;; OPEN waypoint's place and align_base to its heading and pause, from where the robot
;;; is believed to be. The actions run through the same generic precondition checks,
;;; skill requests and effects as any plan; a failed action fails the goal, and the
;;; strategy's recovery (retry, replan) applies, the new expansion starting at the first
;;; waypoint still OPEN. Ordered visits are not a STRIPS goal Fast Downward can take, so
;;; the sequence is built here; each action is still checked against the PDDL model.

(defrule nav-expand-waypoints
  "A SELECTED goal of a BNT task: plan move_base_safe and align_base through the OPEN waypoints."
  (declare (salience ?*SALIENCE-EXPAND-CORE*))
  (task (kind BNT) (state RUNNING))
  ?g <- (goal (id ?id) (mode SELECTED))
  (task-waypoint (state OPEN))
  =>
  (bind ?p (next-id))
  (assert (plan (id ?p) (goal-id ?id)))
  (bind ?r (robot-name))
  (bind ?gr (gripper-name))
  (bind ?from (robot-location))
  (bind ?open (find-all-facts ((?w task-waypoint)) (eq ?w:state OPEN)))
  (bind ?last 0)
  (foreach ?w ?open (bind ?last (max ?last (fact-slot-value ?w index))))
  (loop-for-count (?i 1 ?last)
    (do-for-fact ((?w task-waypoint)) (and (eq ?w:state OPEN) (= ?w:index ?i))
      (if (neq ?from ?w:place) then (plan-append ?p move_base_safe ?from ?w:place ?r ?gr))
      (plan-append ?p align_base ?w:place ?w:heading ?w:pause ?r ?gr)
      (bind ?from ?w:place)))
  (modify ?g (mode EXPANDED)))

(defrule nav-waypoint-visited
  "An align_base reached FINAL at the first OPEN waypoint's place and heading."
  (declare (salience ?*SALIENCE-MONITOR*))
  (plan-action (id ?pa) (action-name align_base) (state FINAL) (param-values ?l ?h $?))
  ?w <- (task-waypoint (index ?i) (state OPEN) (place ?l) (heading ?h))
  (not (task-waypoint (state OPEN) (index ?j&:(< ?j ?i))))
  (not (task-waypoint (visited-by ?pa)))
  =>
  (modify ?w (state VISITED) (visited-by ?pa)))
