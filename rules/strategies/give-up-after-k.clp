;;; give-up-after-k.clp -- after give-up-after failures involving an object (failed skills
;;; or violated preconditions of actions that name it), give the object up: the planner no
;;; longer sees it, task goals pinned to it are dropped, goals of its kind fall to other
;;; instances or become unachievable; the agent carries on with the rest.
;;; Params: give-up-after (K, default 3).

(defrule give-up-object
  "An object was named by give-up-after failed actions: it is GIVEN-UP."
  (declare (salience ?*SALIENCE-GIVE-UP*))
  (object-failures (object ?o) (count ?c&:(>= ?c (param give-up-after 3))))
  (not (object-status (name ?o) (status GIVEN-UP)))
  =>
  (log-info "giving up " ?o " after " ?c " failures")
  (do-for-all-facts ((?s object-status)) (eq ?s:name ?o) (retract ?s))
  (assert (object-status (name ?o) (status GIVEN-UP))))

(defrule drop-task-goal-pinned-to-given-up-object
  "A task goal pinned to a GIVEN-UP object is DROPPED."
  (declare (salience ?*SALIENCE-GIVE-UP*))
  (object-status (name ?o) (status GIVEN-UP))
  ?t <- (task-goal (state OPEN) (obj ?o))
  =>
  (modify ?t (state DROPPED) (reason (str-cat "gave up " ?o))))
