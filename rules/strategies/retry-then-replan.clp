;;; retry-then-replan.clp -- retry a failed action up to max-retries times (before retrying a
;;; pick, forget that its location was perceived and perceive it again); when the retries
;;; are used up the action fails and replan-on-failure.clp replans.
;;; A violated precondition is not retried: the beliefs say it cannot succeed.
;;; Params: max-retries (default 2).

(defrule retry-failed-action
  "A failed action (not a pick) with retries left is PENDING again."
  ?pa <- (plan-action (state EXECUTION-FAILED) (action-name ?n&~pick)
                      (failure-reason ~PRECONDITION_VIOLATED)
                      (attempts ?k&:(< ?k (param max-retries 2))))
  =>
  (log-info "retrying " ?n " (attempt " (+ ?k 2) ")")
  (modify ?pa (state PENDING) (attempts (+ ?k 1))))

(defrule retry-failed-pick-after-perceiving
  "A failed pick with retries left: perceive its location again first, then retry."
  ?pa <- (plan-action (plan-id ?p) (goal-id ?g) (order ?o) (state EXECUTION-FAILED)
                      (action-name pick) (param-values ?obj ?l ?robot ?gripper)
                      (failure-reason ~PRECONDITION_VIOLATED)
                      (attempts ?k&:(< ?k (param max-retries 2))))
  =>
  (log-info "re-perceiving " ?l " before retrying pick " ?obj " (attempt " (+ ?k 2) ")")
  (belief-remove perceived ?l)
  (bind ?id (next-id))
  (assert (plan-action (id ?id) (plan-id ?p) (goal-id ?g) (order (- ?o 0.5))
                       (action-name perceive_location) (param-values ?l ?robot ?gripper)))
  (modify ?pa (state PENDING) (attempts (+ ?k 1))))
