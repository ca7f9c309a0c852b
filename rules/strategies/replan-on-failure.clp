;;; replan-on-failure.clp -- the 2016 behaviour: any failed action aborts the plan (the core
;;; fails the goal); formulate a new goal, which the planner expands from the current beliefs.
;;; Params: max-goals (bound on goals per task, default 10).

(defrule replan-after-failed-goal
  ?g <- (goal (id ?id) (mode EVALUATED) (outcome FAILED) (message ?why))
  (task (state RUNNING))
  (task-goal (state OPEN))
  (not (goal (parent ?id)))
  (test (< (goal-count) (param max-goals 10)))
  =>
  (log-info "replanning after goal " ?id " failed: " ?why)
  (formulate-goal ?id))
