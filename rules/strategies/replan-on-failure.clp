;;; replan-on-failure.clp -- the 2016 behaviour: any failed action aborts the plan (the core
;;; fails the goal); formulate a new goal, which the planner expands from the current beliefs.
;;; Only goals that failed while executing a plan are replanned: a goal the planner could not
;;; expand (unsolvable, timeout, error) would fail the same way from the same beliefs.
;;; Params: max-goals (bound on goals per task, default 10).

(defrule replan-after-failed-goal
  "A goal failed while executing its plan and task goals are open: formulate its replan."
  ?g <- (goal (id ?id) (mode EVALUATED) (outcome FAILED) (message ?why))
  (task (state RUNNING))
  (or (task-goal (state OPEN)) (task-waypoint (state OPEN)))
  (plan (goal-id ?id))
  (not (goal (replans ?id)))
  (test (< (goal-count) (param max-goals 10)))
  =>
  (log-info "replanning after goal " ?id " failed: " ?why)
  (modify ?g (mode RETRACTED))
  (formulate-goal ?id))
