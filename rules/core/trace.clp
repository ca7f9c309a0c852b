;;; trace.clp -- every new version of a goal, plan-action or task fact is reported to Python
;;; (trace-event) before any other rule fires, so the trace holds the exact lifecycle.

(defrule trace-goal
  (declare (salience 100))
  (goal (id ?id) (mode ?m) (outcome ?o) (parent ?p) (message ?msg))
  =>
  (trace-event goal ?id ?m ?o ?p ?msg))

(defrule trace-plan-action
  (declare (salience 100))
  (plan-action (id ?id) (goal-id ?g) (action-name ?n) (param-values $?v) (state ?s)
               (failure-reason ?r) (message ?msg))
  =>
  (trace-event plan-action ?id ?s ?g ?r ?msg ?n ?v))

(defrule trace-task
  (declare (salience 100))
  (task (state ?s) (message ?msg))
  =>
  (trace-event task 0 ?s ?msg))
