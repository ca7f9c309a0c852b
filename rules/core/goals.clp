;;; goals.clp -- the goal lifecycle (CLIPS Executive):
;;; FORMULATED -> SELECTED -> EXPANDED -> COMMITTED -> DISPATCHED -> FINISHED -> EVALUATED
;;; -> RETRACTED, outcome COMPLETED, FAILED or REJECTED. One TRANSPORT goal at a time covers
;;; every open task goal. Expansion is the strategy's (expand-planner.clp or rules-only.clp);
;;; what follows a FAILED goal is the strategy's too (e.g. replan-on-failure.clp).

(defrule goal-formulate-first
  "The task has open task goals (or BNT waypoints) and no goal was formulated yet."
  (task (state RUNNING))
  (or (task-goal (state OPEN)) (task-waypoint (state OPEN)))
  (not (goal))
  =>
  (formulate-goal nil))

(defrule goal-formulate-continue
  "The last goal completed but task goals are still open (e.g. one was left unassigned)."
  (task (state RUNNING))
  (or (task-goal (state OPEN)) (task-waypoint (state OPEN)))
  ?g <- (goal (id ?id) (mode EVALUATED) (outcome COMPLETED))
  (not (goal (replans ?id)))
  (test (< (goal-count) (param max-goals 10)))
  =>
  (modify ?g (mode RETRACTED))
  (formulate-goal ?id))

(defrule goal-select
  "One goal at a time, and not while the last action's sensor readings are still to come."
  (not (sensing-pending))
  ?g <- (goal (mode FORMULATED))
  (not (goal (mode SELECTED|EXPANDED|COMMITTED|DISPATCHED|FINISHED)))
  =>
  (modify ?g (mode SELECTED)))

(defrule goal-commit
  "An EXPANDED goal with a plan is COMMITTED to it."
  ?g <- (goal (id ?id) (mode EXPANDED))
  (plan (goal-id ?id))
  =>
  (modify ?g (mode COMMITTED)))

(defrule goal-dispatch
  "A COMMITTED goal is DISPATCHED: its plan actions may run."
  ?g <- (goal (mode COMMITTED))
  =>
  (modify ?g (mode DISPATCHED)))

(defrule goal-plan-completed
  "Every action of a (non-incremental) plan reached FINAL."
  ?g <- (goal (id ?id) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?id) (incremental FALSE))
  (not (plan-action (plan-id ?p) (state ~FINAL)))
  =>
  (modify ?g (mode FINISHED) (outcome COMPLETED)))

(defrule goal-plan-action-failed
  "An action of a (non-incremental) plan FAILED: the goal fails with the action's reason."
  ?g <- (goal (id ?id) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?id) (incremental FALSE))
  (plan-action (plan-id ?p) (state FAILED) (action-name ?n) (param-values $?v)
               (failure-reason ?r) (message ?m))
  =>
  (modify ?g (mode FINISHED) (outcome FAILED)
          (message (str-cat ?n " " (implode$ ?v) ": " ?r (if (neq ?m "") then " " else "") ?m))))

(defrule goal-evaluate
  "A FINISHED goal is EVALUATED (recovery rules read EVALUATED goals)."
  (declare (salience ?*SALIENCE-GOAL-EVALUATE*))
  ?g <- (goal (mode FINISHED))
  =>
  (modify ?g (mode EVALUATED)))

(defrule goal-retract
  "An EVALUATED goal no recovery rule took is RETRACTED."
  (declare (salience ?*SALIENCE-GOAL-RETRACT*))
  ?g <- (goal (mode EVALUATED))
  =>
  (modify ?g (mode RETRACTED)))
