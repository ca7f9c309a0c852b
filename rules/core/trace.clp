;;; trace.clp -- every new version of a goal, plan-action or task fact is reported to Python
;;; (trace-event) before any other rule fires, so the trace holds the exact lifecycle.

(defrule trace-goal
  "Report a new version of a goal to the trace."
  (declare (salience ?*SALIENCE-TRACE*))
  (goal (id ?id) (mode ?m) (outcome ?o) (replans ?r) (message ?msg))
  =>
  (trace-event goal ?id ?m ?o ?r ?msg))

(defrule trace-plan-action
  "Report a new version of a plan action to the trace."
  (declare (salience ?*SALIENCE-TRACE*))
  (plan-action (id ?id) (goal-id ?g) (action-name ?n) (param-values $?v) (state ?s)
               (failure-reason ?r) (message ?msg))
  =>
  (trace-event plan-action ?id ?s ?g ?r ?msg ?n ?v))

(defrule trace-task
  "Report a new version of the task to the trace."
  (declare (salience ?*SALIENCE-TRACE*))
  (task (state ?s) (message ?msg))
  =>
  (trace-event task 0 ?s ?msg))
