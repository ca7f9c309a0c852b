;;; replan-on-mismatch.clp -- when an observation removed a belief that a remaining action
;;; of the dispatched plan needs as a precondition, fail the goal at once (between actions),
;;; before anything fails; replan-on-failure.clp then replans from the corrected beliefs.

(defrule mismatch-invalidates-plan
  "An observation removed a belief a PENDING action of the dispatched plan needs: fail the goal."
  (declare (salience ?*SALIENCE-MISMATCH*))
  ?m <- (belief-mismatch (handled FALSE) (goal-id ?g) (predicate ?p) (args $?a))
  ?goal <- (goal (id ?g) (mode DISPATCHED))
  (plan-action (goal-id ?g) (id ?aid) (state PENDING) (action-name ?n) (param-values $?v))
  (pa-precondition (action-id ?aid) (predicate ?p) (args $?a) (negated FALSE))
  (not (plan-action (goal-id ?g)
                    (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EXECUTION-FAILED|EFFECTS-APPLIED)))
  =>
  (modify ?m (handled TRUE))
  (modify ?goal (mode FINISHED) (outcome FAILED)
          (message (str-cat "mismatch: (" ?p " " (implode$ ?a) ") no longer holds, needed by "
                            ?n " " (implode$ ?v)))))
