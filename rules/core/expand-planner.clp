;;; expand-planner.clp -- expansion by the planner: a SELECTED goal is handed to Python
;;; (plan-goal, agent/kb/expansion.py), which snapshots the beliefs, calls Fast Downward and
;;; asserts the validated plan as plan / plan-action facts. Planning outcomes come back
;;; as values: EXPANDED, or FAILED / REJECTED with a message.

(defrule expand-goal-with-planner
  "A SELECTED goal is expanded by Fast Downward (plan-goal): EXPANDED, or FINISHED with why not."
  ?g <- (goal (id ?id) (mode SELECTED))
  =>
  (bind ?res (plan-goal ?id))
  (bind ?outcome (nth$ 1 ?res))
  (if (eq ?outcome EXPANDED)
    then (modify ?g (mode EXPANDED))
    else (modify ?g (mode FINISHED) (outcome ?outcome) (message (nth$ 2 ?res)))))
