;;; search.clp -- look for objects that went missing from a table. When a task goal is
;;; UNACHIEVABLE because every instance of its kind is LOST, one of them was last missed on
;;; a table (someone moved it, or perception missed it; an object that fell off the
;;; platform lies on the floor, where no table search finds it), and no other goal is
;;; active, a SEARCH goal drives a
;;; nearest-neighbour tour over the locations not searched yet (START and EXIT have no
;;; tables) and perceives each. The monitor rules turn a sighting into a belief again, the
;;; task goal reopens, the search stops after the current action, and the next transport
;;; goal plans for the object. A tour visits every location once; when it ends without
;;; a find (someone may have moved the object again), another tour starts, up to the
;;; param max-search-rounds (default 2).

(deffunction search-wanted
  "TRUE when an UNACHIEVABLE task goal has a LOST object of its kind missed on a table."
  ()
  (any-factp ((?t task-goal) (?d domain-object) (?s object-status) (?m belief-mismatch))
             (and (eq ?t:state UNACHIEVABLE) (eq ?d:kind ?t:object-type)
                  (eq ?s:name ?d:name) (eq ?s:status LOST) (eq ?m:kind MISSING)
                  (eq ?m:predicate on) (eq (nth$ 1 ?m:args) ?d:name))))

(deffunction search-locations
  "Locations not searched yet, START and EXIT excepted."
  ()
  (bind ?todo (create$))
  (do-for-all-facts ((?d domain-object))
                    (and (eq ?d:type location) (neq ?d:name start) (neq ?d:name exit)
                         (not (any-factp ((?v search-visit)) (eq ?v:location ?d:name))))
    (bind ?todo (create$ ?todo ?d:name)))
  ?todo)

(defrule search-formulate
  "No goal is active and a LOST object was missed on a table: formulate a SEARCH goal."
  (declare (salience ?*SALIENCE-SEARCH-FORMULATE*))
  (task (state RUNNING))
  (not (goal (mode ~RETRACTED)))
  (task-goal (state UNACHIEVABLE) (object-type ?k))
  (domain-object (name ?o) (kind ?k))
  (object-status (name ?o) (status LOST))
  (belief-mismatch (kind MISSING) (predicate on) (args ?o $?))
  (not (wm-fact (predicate holding)))
  (or (not (search-round)) (search-round))  ; re-checked when a new round starts
  (test (> (length$ (search-locations)) 0))
  =>
  (log-info "searching for " ?o)
  (assert (goal (id (next-id)) (class SEARCH) (mode FORMULATED))))

(defrule search-next-round
  "A tour saw every location and the object is still missing: forget the visits once more."
  (declare (salience ?*SALIENCE-SEARCH-ROUND*))
  (task (state RUNNING))
  (not (goal (mode ~RETRACTED)))
  (test (search-wanted))
  (test (= (length$ (search-locations)) 0))
  ?r <- (search-round (n ?n&:(< ?n (param max-search-rounds 2))))
  =>
  (do-for-all-facts ((?v search-visit)) TRUE (retract ?v))
  (modify ?r (n (+ ?n 1))))

(defrule search-count-first-round
  "The first SEARCH goal starts round 1."
  (goal (class SEARCH))
  (not (search-round))
  =>
  (assert (search-round (n 1))))

(defrule search-expand
  "A SELECTED SEARCH goal: a nearest-neighbour tour perceiving every location not searched yet."
  (declare (salience ?*SALIENCE-EXPAND-CORE*))
  ?g <- (goal (id ?id) (class SEARCH) (mode SELECTED))
  =>
  (bind ?p (next-id))
  (assert (plan (id ?p) (goal-id ?id)))
  (bind ?r (robot-name))
  (bind ?gr (gripper-name))
  (bind ?from (robot-location))
  (bind ?todo (search-locations))
  (while (> (length$ ?todo) 0)
    (bind ?next (nearest-location ?from ?todo))
    (bind ?todo (delete-member$ ?todo ?next))
    (if (neq ?next ?from) then (plan-append ?p move_base_safe ?from ?next ?r ?gr))
    (if (or (neq ?next ?from) (not (belief-holds perceived ?next)))
      then (plan-append ?p perceive_location ?next ?r ?gr)
      else (assert (search-visit (location ?next))))
    (bind ?from ?next))
  (modify ?g (mode EXPANDED)))

(defrule search-visited
  "A perceive of the running tour finished (recorded before the goal is checked)."
  (declare (salience ?*SALIENCE-GOAL-PROGRESS*))
  (goal (id ?g) (class SEARCH) (mode DISPATCHED))
  (plan-action (goal-id ?g) (action-name perceive_location) (state FINAL) (param-values ?l $?))
  (not (search-visit (location ?l)))
  =>
  (assert (search-visit (location ?l))))

(defrule search-found
  "Nothing is missing any more: drop the rest of the tour."
  (declare (salience ?*SALIENCE-GOAL-CHECK*))
  ?goal <- (goal (id ?g) (class SEARCH) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g))
  (not (plan-action (plan-id ?p)
                    (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EXECUTION-FAILED|EFFECTS-APPLIED)))
  (test (not (search-wanted)))
  =>
  (do-for-all-facts ((?a plan-action)) (and (eq ?a:plan-id ?p) (eq ?a:state PENDING))
    (retract ?a))
  (modify ?goal (mode FINISHED) (outcome COMPLETED)))
