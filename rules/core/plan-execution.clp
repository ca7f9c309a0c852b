;;; plan-execution.clp -- plan actions, one at a time:
;;; PENDING -> WAITING -> RUNNING -> EXECUTION-SUCCEEDED -> EFFECTS-APPLIED -> FINAL
;;;                               -> EXECUTION-FAILED -> (strategy: retry) or FAILED.
;;; Preconditions and effects come from the domain-* facts of the PDDL file, never per action.

(defrule pa-ground-preconditions
  (declare (salience 30))
  ?pa <- (plan-action (id ?id) (grounded FALSE) (action-name ?op) (param-values $?v))
  (domain-operator (name ?op) (param-names $?names&:(= (length$ ?names) (length$ ?v))))
  =>
  (ground-preconditions ?id ?op ?v)
  (modify ?pa (grounded TRUE)))

(defrule pa-unknown-operator
  (declare (salience 30))
  ?pa <- (plan-action (grounded FALSE) (state PENDING) (action-name ?op) (param-values $?v))
  (not (domain-operator (name ?op) (param-names $?names&:(= (length$ ?names) (length$ ?v)))))
  =>
  (modify ?pa (state FAILED) (failure-reason UNKNOWN_ACTION)
          (message (str-cat "no operator " ?op " with " (length$ ?v) " parameters"))))

(defrule pa-select-next
  "Sequential selection: the PENDING action of lowest order, when none is in progress
  and no sensor reading of the last action is still to come (sensing-pending)."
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
  "All grounded preconditions hold in the beliefs: request the skill."
  ?pa <- (plan-action (id ?id) (state WAITING) (goal-id ?g) (action-name ?n) (param-values $?v))
  (test (eq (violated-precondition ?id) ""))
  =>
  (bind ?sid (next-id))
  (assert (skill-request (id ?sid) (action-name ?n) (args ?v) (plan-action-id ?id) (goal-id ?g)))
  (modify ?pa (state RUNNING) (skill-id ?sid)))

(defrule pa-precondition-violated
  ?pa <- (plan-action (id ?id) (state WAITING) (param-values $?v))
  (test (neq (violated-precondition ?id) ""))
  =>
  (count-failure ?v)
  (modify ?pa (state EXECUTION-FAILED) (failure-reason PRECONDITION_VIOLATED)
          (message (str-cat "precondition " (violated-precondition ?id) " does not hold"))))

(defrule pa-skill-succeeded
  ?r <- (skill-result (id ?sid) (outcome SUCCEEDED))
  ?q <- (skill-request (id ?sid))
  ?pa <- (plan-action (state RUNNING) (skill-id ?sid))
  =>
  (retract ?r ?q)
  (modify ?pa (state EXECUTION-SUCCEEDED)))

(defrule pa-skill-failed
  ?r <- (skill-result (id ?sid) (outcome FAILED) (reason ?why) (message ?m))
  ?q <- (skill-request (id ?sid))
  ?pa <- (plan-action (state RUNNING) (skill-id ?sid) (param-values $?v))
  =>
  (retract ?r ?q)
  (count-failure ?v)
  (modify ?pa (state EXECUTION-FAILED) (failure-reason ?why) (message ?m)))

(defrule skill-result-unknown
  (declare (salience -5))
  ?r <- (skill-result (id ?sid))
  (not (plan-action (state RUNNING) (skill-id ?sid)))
  =>
  (log-info "ignoring a skill result for unknown request " ?sid)
  (retract ?r))

(defrule pa-apply-effects
  ?pa <- (plan-action (state EXECUTION-SUCCEEDED) (action-name ?n) (param-values $?v))
  =>
  (apply-effects ?n ?v)
  (modify ?pa (state EFFECTS-APPLIED)))

(defrule pa-final
  ?pa <- (plan-action (state EFFECTS-APPLIED))
  =>
  (modify ?pa (state FINAL)))

(defrule pa-execution-failed-default
  "No strategy rule took the failure (e.g. a retry): the action FAILED."
  (declare (salience -50))
  ?pa <- (plan-action (state EXECUTION-FAILED))
  =>
  (modify ?pa (state FAILED)))
