;;; plan-execution.clp -- plan actions, one at a time:
;;; PENDING -> WAITING -> RUNNING -> EXECUTION-SUCCEEDED -> EFFECTS-APPLIED -> FINAL
;;;                               -> EXECUTION-FAILED -> (strategy: retry) or FAILED.
;;; Preconditions and effects come from the domain-* facts of the PDDL file, never per action.
;;; Whether a grounded precondition holds is a fact (pa-precondition, slot holds) that the
;;; pa-*precondition-satisfied/-unsatisfied rules keep in step with the beliefs while the
;;; action is PENDING or WAITING (after the Fawkes CLIPS Executive's grounded formulas with
;;; is-satisfied); dispatch only reads those facts, so the trace shows why an action fails
;;; before dispatch.

(defrule pa-ground-preconditions
  "A new plan action of a known operator: assert its grounded precondition literals."
  (declare (salience ?*SALIENCE-PA-GROUND*))
  ?pa <- (plan-action (id ?id) (grounded FALSE) (action-name ?op) (param-values $?v))
  (domain-operator (name ?op) (param-names $?names&:(= (length$ ?names) (length$ ?v))))
  =>
  (ground-preconditions ?id ?op ?v)
  (modify ?pa (grounded TRUE)))

(defrule pa-unknown-operator
  "A new plan action names no operator of that arity: it FAILED (UNKNOWN_ACTION)."
  (declare (salience ?*SALIENCE-PA-GROUND*))
  ?pa <- (plan-action (grounded FALSE) (state PENDING) (action-name ?op) (param-values $?v))
  (not (domain-operator (name ?op) (param-names $?names&:(= (length$ ?names) (length$ ?v)))))
  =>
  (modify ?pa (state FAILED) (failure-reason UNKNOWN_ACTION)
          (message (str-cat "no operator " ?op " with " (length$ ?v) " parameters"))))

;;; ---- grounded preconditions: holds follows the beliefs (open actions only) ----
(defrule pa-precondition-satisfied
  "A positive precondition of an open action is believed now: holds TRUE."
  (declare (salience ?*SALIENCE-PA-CHECK*))
  ?c <- (pa-precondition (action-id ?id) (negated FALSE) (holds FALSE)
                         (predicate ?pred) (args $?args))
  (plan-action (id ?id) (state PENDING|WAITING))
  (wm-fact (predicate ?pred) (args $?args))
  =>
  (modify ?c (holds TRUE)))

(defrule pa-precondition-unsatisfied
  "A positive precondition of an open action is no longer believed: holds FALSE."
  (declare (salience ?*SALIENCE-PA-CHECK*))
  ?c <- (pa-precondition (action-id ?id) (negated FALSE) (holds TRUE)
                         (predicate ?pred) (args $?args))
  (plan-action (id ?id) (state PENDING|WAITING))
  (not (wm-fact (predicate ?pred) (args $?args)))
  =>
  (modify ?c (holds FALSE)))

(defrule pa-negated-precondition-satisfied
  "A negated precondition of an open action: the atom is not believed now, holds TRUE."
  (declare (salience ?*SALIENCE-PA-CHECK*))
  ?c <- (pa-precondition (action-id ?id) (negated TRUE) (holds FALSE)
                         (predicate ?pred) (args $?args))
  (plan-action (id ?id) (state PENDING|WAITING))
  (not (wm-fact (predicate ?pred) (args $?args)))
  =>
  (modify ?c (holds TRUE)))

(defrule pa-negated-precondition-unsatisfied
  "A negated precondition of an open action: the atom is believed now, holds FALSE."
  (declare (salience ?*SALIENCE-PA-CHECK*))
  ?c <- (pa-precondition (action-id ?id) (negated TRUE) (holds TRUE)
                         (predicate ?pred) (args $?args))
  (plan-action (id ?id) (state PENDING|WAITING))
  (wm-fact (predicate ?pred) (args $?args))
  =>
  (modify ?c (holds FALSE)))

;;; ---- selection, dispatch, results, effects ----
;;; Sequential selection: the PENDING action of lowest order, when none is in progress and
;;; no sensor reading of the last action is still to come (sensing-pending).
(defrule pa-select-next
  "The PENDING action of lowest order goes WAITING when no action of its plan is in progress."
  (not (sensing-pending))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g))
  ?pa <- (plan-action (plan-id ?p) (state PENDING) (order ?o) (grounded TRUE))
  (not (plan-action (plan-id ?p) (state PENDING) (order ?o2&:(< ?o2 ?o))))
  (not (plan-action (plan-id ?p)
                    (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EXECUTION-FAILED|EFFECTS-APPLIED)))
  =>
  (modify ?pa (state WAITING)))

(defrule pa-dispatch
  "Every grounded precondition of the WAITING action holds: request the skill."
  ?pa <- (plan-action (id ?id) (state WAITING) (goal-id ?g) (action-name ?n) (param-values $?v))
  (not (pa-precondition (action-id ?id) (holds FALSE)))
  =>
  (bind ?sid (next-id))
  (assert (skill-request (id ?sid) (action-name ?n) (args ?v) (plan-action-id ?id) (goal-id ?g)))
  (modify ?pa (state RUNNING) (skill-id ?sid)))

(defrule pa-precondition-violated
  "A grounded precondition of the WAITING action does not hold: it fails before dispatch."
  ?pa <- (plan-action (id ?id) (state WAITING) (param-values $?v))
  (exists (pa-precondition (action-id ?id) (holds FALSE)))
  =>
  (count-failure ?v)
  (modify ?pa (state EXECUTION-FAILED) (failure-reason PRECONDITION_VIOLATED)
          (message (str-cat "precondition " (failed-precondition ?id) " does not hold"))))

(defrule pa-skill-succeeded
  "The skill of a RUNNING action succeeded: EXECUTION-SUCCEEDED."
  ?r <- (skill-result (id ?sid) (outcome SUCCEEDED))
  ?q <- (skill-request (id ?sid))
  ?pa <- (plan-action (state RUNNING) (skill-id ?sid))
  =>
  (retract ?r ?q)
  (modify ?pa (state EXECUTION-SUCCEEDED)))

(defrule pa-skill-failed
  "The skill of a RUNNING action failed: EXECUTION-FAILED with the skill's reason."
  ?r <- (skill-result (id ?sid) (outcome FAILED) (reason ?why) (message ?m))
  ?q <- (skill-request (id ?sid))
  ?pa <- (plan-action (state RUNNING) (skill-id ?sid) (param-values $?v))
  =>
  (retract ?r ?q)
  (count-failure ?v)
  (modify ?pa (state EXECUTION-FAILED) (failure-reason ?why) (message ?m)))

(defrule skill-result-unknown
  "A skill result no RUNNING action waits for is logged and dropped."
  (declare (salience ?*SALIENCE-RESULT-UNKNOWN*))
  ?r <- (skill-result (id ?sid))
  (not (plan-action (state RUNNING) (skill-id ?sid)))
  =>
  (log-info "ignoring a skill result for unknown request " ?sid)
  (retract ?r))

(defrule pa-apply-effects
  "A succeeded action's effects enter the beliefs (PDDL semantics): EFFECTS-APPLIED."
  ?pa <- (plan-action (state EXECUTION-SUCCEEDED) (action-name ?n) (param-values $?v))
  =>
  (apply-effects ?n ?v)
  (modify ?pa (state EFFECTS-APPLIED)))

(defrule pa-final
  "An action whose effects are applied is FINAL."
  ?pa <- (plan-action (state EFFECTS-APPLIED))
  =>
  (modify ?pa (state FINAL)))

(defrule pa-execution-failed-default
  "No strategy rule took the failure (e.g. a retry): the action FAILED."
  (declare (salience ?*SALIENCE-PA-FAILED-DEFAULT*))
  ?pa <- (plan-action (state EXECUTION-FAILED))
  =>
  (modify ?pa (state FAILED)))
