;;; saliences.clp -- the salience register (loaded first, before the templates).
;;; Every rule that needs a salience names one of these; no rule file writes a number.
;;; Higher fires first. A salience here shields one rule area from another in one
;;; direction only (e.g. beliefs are corrected by the monitor before any action is chosen
;;; from them); two areas that wait on each other through saliences are a design error.
;;; Rules without a salience run at 0: goal lifecycle steps, action selection and dispatch,
;;; skill results, effects, recovery strategies. Adding a level: add it here, in order, with
;;; the reason (tests/agent/test_rule_files.py fails on a literal salience in any rule file).
;;; The values are those the rule files used as literals before the register existed, so
;;; the order of firings did not change when the register was introduced.

(defglobal
  ;; trace.clp: every new version of a goal, plan action or task is reported first
  ?*SALIENCE-TRACE* = 100
  ;; experience.clp: count a skill's attempt and failure before its result is consumed
  ?*SALIENCE-EXPERIENCE* = 40
  ;; plan-execution.clp: ground a new plan action's preconditions (or fail an unknown action)
  ?*SALIENCE-PA-GROUND* = 30
  ;; plan-execution.clp: keep each grounded precondition's `holds` in step with the beliefs,
  ;; before anything reads it (dispatch at 0, mismatch checks at 10)
  ?*SALIENCE-PA-CHECK* = 28
  ;; task.clp: a task goal is achieved as soon as the beliefs show it
  ?*SALIENCE-TASK-PROGRESS* = 25
  ;; revalidate-suffix.clp: see a sighting of a LOST object before the monitor applies it
  ?*SALIENCE-RV-FOUND* = 21
  ;; monitor.clp: observations correct the beliefs; navigation.clp: a waypoint is visited
  ?*SALIENCE-MONITOR* = 20
  ;; monitor.clp: an observation is retracted after every monitor rule has seen it
  ?*SALIENCE-MONITOR-DONE* = 19
  ;; give-up-after-k.clp: give an object up before any goal plans with it again
  ?*SALIENCE-GIVE-UP* = 15
  ;; navigation.clp, search.clp: their goals are expanded before the strategy's expansion
  ?*SALIENCE-EXPAND-CORE* = 10
  ;; replan-on-mismatch.clp: a contradicted belief fails the plan before its next action
  ?*SALIENCE-MISMATCH* = 10
  ;; revalidate-suffix.clp: take a failed action or a mismatch before the core defaults,
  ;; then decide between actions, in this order of preference (before pa-select-next at 0)
  ?*SALIENCE-RV-CLAIM* = 10
  ?*SALIENCE-RV-NOTHING-LEFT* = 9
  ?*SALIENCE-RV-CONTINUE* = 8
  ?*SALIENCE-RV-KEEP-PLAN* = 8
  ?*SALIENCE-RV-PERCEIVE* = 7
  ?*SALIENCE-RV-RETRY* = 6
  ?*SALIENCE-RV-SUBSTITUTE* = 5
  ?*SALIENCE-RV-FETCH* = 4
  ?*SALIENCE-RV-SKIP-LOST* = 3
  ?*SALIENCE-RV-REPLAN* = 2
  ;; search.clp: record a finished perceive before the tour's goal is checked
  ;; rules-only.clp: an idle incremental plan completes or runs out of budget before a
  ;; next action is added
  ?*SALIENCE-GOAL-PROGRESS* = 6
  ;; search.clp: stop the tour when nothing is missing any more
  ?*SALIENCE-GOAL-CHECK* = 5
  ;; task.clp: release a task goal from an unusable object, then decide achievability
  ?*SALIENCE-TASK-GOAL-RELEASE* = 5
  ?*SALIENCE-TASK-GOAL-STATUS* = 4
  ;; revalidate-suffix.clp: a claimed revalidation is decided only after the task goals
  ;; have settled (below TASK-GOAL-STATUS), and before the next action is selected (at 0)
  ?*SALIENCE-RV-READY* = 3
  ;; rules-only.clp: the greedy choice of the next action, in this order of preference
  ?*SALIENCE-RO-PLACE* = 5
  ?*SALIENCE-RO-STAGE* = 4
  ?*SALIENCE-RO-UNSTAGE* = 3
  ?*SALIENCE-RO-PICK* = 2
  ?*SALIENCE-RO-MOVE* = 1
  ;; learned-costs.clp: log the experience behind a plan before the planner expands the goal
  ?*SALIENCE-LC-NOTE* = 1
  ?*SALIENCE-RO-STUCK* = -1
  ;; plan-execution.clp: a skill result nobody waits for is dropped after the others ran
  ?*SALIENCE-RESULT-UNKNOWN* = -5
  ;; goals.clp: evaluate, then retract a finished goal, after recovery rules had their turn
  ?*SALIENCE-GOAL-EVALUATE* = -10
  ?*SALIENCE-GOAL-RETRACT* = -20
  ;; search.clp: start another search round, or a search, when no goal is active
  ?*SALIENCE-SEARCH-ROUND* = -24
  ?*SALIENCE-SEARCH-FORMULATE* = -25
  ;; task.clp: the task ends when nothing else can fire
  ?*SALIENCE-TASK-END* = -30
  ;; plan-execution.clp: an execution failure no strategy took (e.g. by a retry) fails
  ?*SALIENCE-PA-FAILED-DEFAULT* = -50)
