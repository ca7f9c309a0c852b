;;; learned-costs.clp -- plan with failure-aware costs learned from experience. The core
;;; counts attempts and failures of every skill per action, place and object kind
;;; (core/experience.clp; loaded from and saved to an --experience file). With the param
;;; cost-model expected (strategies.yaml), the planner expansion (agent/kb/expansion.py)
;;; hands those counts to the problem generator (planning/problem.py: expected_costs),
;;; which prices a move into a place by its posterior failure rate (Beta prior):
;;; path / (1 - p) scaled to the prior, plus failure-cost per expected failure, and the
;;; use of an instance for a goal by the failure rates of picking it at its table and
;;; putting it down at the goal (planning/problem.py: serve_costs; they count where a type
;;; has extra instances, so the planner chooses which serves). The planner then avoids
;;; visiting failure-prone places more often than it must, and grasping at tables whose
;;; grasps fail when another instance stands elsewhere. Failures
;;; are handled by the file loaded before this one (replan-on-failure.clp, or
;;; revalidate-suffix.clp in the hybrid). This file only records, for the trace, what
;;; experience each plan is made with.


(deftemplate lc-noted
  "The experience behind goal-id's expected costs was logged."
  (slot goal-id (type INTEGER)))

(defrule lc-plan-with-experience
  "A goal is about to be expanded: log how much experience the expected costs rest on."
  (declare (salience ?*SALIENCE-LC-NOTE*))
  (goal (id ?id) (mode SELECTED))
  (not (lc-noted (goal-id ?id)))
  =>
  (bind ?n 0)
  (bind ?f 0)
  (do-for-all-facts ((?e experience)) (eq ?e:action move_base_safe)
    (bind ?n (+ ?n ?e:attempts))
    (bind ?f (+ ?f ?e:failures)))
  (log-info "learned-costs: goal " ?id " planned with expected move costs from " ?n
            " moves, " ?f " failed")
  (assert (lc-noted (goal-id ?id))))
