;;; functions.clp -- helpers the core and strategy rules share (loaded after templates).
;;; Python functions rules may call are registered by agent/kb/gateway.py (one list,
;;; PYTHON_FUNCTIONS; rules/README.md lists them).

(deffunction ground-args
  "Replace parameter indices in ?args by the values of ?values; keep constants."
  (?values ?args)
  (bind ?out (create$))
  (foreach ?a ?args
    (if (integerp ?a)
      then (bind ?out (create$ ?out (nth$ ?a ?values)))
      else (bind ?out (create$ ?out ?a))))
  ?out)

(deffunction belief-holds
  "Is the atom (?pred $?args) believed (a wm-fact)?"
  (?pred $?args)
  (any-factp ((?f wm-fact)) (and (eq ?f:predicate ?pred) (eq ?f:args ?args))))

(deffunction belief-add
  "Believe the atom (?pred $?args) unless it is believed already."
  (?pred $?args)
  (if (not (belief-holds ?pred ?args))
    then (assert (wm-fact (predicate ?pred) (args ?args)))))

(deffunction belief-remove
  "Stop believing the atom (?pred $?args)."
  (?pred $?args)
  (do-for-all-facts ((?f wm-fact)) (and (eq ?f:predicate ?pred) (eq ?f:args ?args))
    (retract ?f)))

(deffunction apply-effects
  "Apply the effects of a grounded action: deletes first, then adds (PDDL)."
  (?op $?values)
  (do-for-all-facts ((?e domain-effect)) (and (eq ?e:operator ?op) (eq ?e:negated TRUE))
    (belief-remove ?e:predicate (ground-args ?values ?e:args)))
  (do-for-all-facts ((?e domain-effect)) (and (eq ?e:operator ?op) (eq ?e:negated FALSE))
    (belief-add ?e:predicate (ground-args ?values ?e:args))))

;;; The pa-precondition facts start with (holds FALSE); the rules of plan-execution.clp set
;;; and keep `holds` from the beliefs.
(deffunction ground-preconditions
  "Assert the grounded precondition literals of plan action ?id."
  (?id ?op $?values)
  (do-for-all-facts ((?p domain-precondition)) (eq ?p:operator ?op)
    (assert (pa-precondition (action-id ?id) (predicate ?p:predicate)
                             (args (ground-args ?values ?p:args)) (negated ?p:negated)))))

(deffunction literal-text
  "A literal as text for messages, e.g. (at youbot s1) or (not perceived s1)."
  (?negated ?pred $?args)
  (str-cat (if (eq ?negated TRUE) then "(not " else "(") ?pred " " (implode$ ?args) ")"))

(deffunction failed-precondition
  "The text of plan action ?id's first precondition fact with holds FALSE."
  (?id)
  (bind ?msg "")
  (do-for-fact ((?p pa-precondition)) (and (eq ?p:action-id ?id) (eq ?p:holds FALSE))
    (bind ?msg (literal-text ?p:negated ?p:predicate ?p:args)))
  ?msg)

(deffunction plan-add
  "Add action (?name $?args) to plan ?plan of goal ?goal at position ?order; return its id."
  (?plan ?goal ?order ?name $?args)
  (bind ?id (next-id))
  (assert (plan-action (id ?id) (plan-id ?plan) (goal-id ?goal) (order ?order)
                       (action-name ?name) (param-values ?args)))
  ?id)

;;; plan-append scans the plan's actions for the last order: for a few actions at a time.
;;; A caller that appends many in a row keeps the order itself and calls plan-add.
(deffunction plan-append
  "Append action (?name $?args) after the last action of plan ?plan; return its id."
  (?plan ?name $?args)
  (bind ?goal nil)
  (do-for-fact ((?p plan)) (eq ?p:id ?plan) (bind ?goal ?p:goal-id))
  (bind ?order 0)
  (do-for-all-facts ((?a plan-action)) (eq ?a:plan-id ?plan) (bind ?order (max ?order ?a:order)))
  (plan-add ?plan ?goal (+ ?order 1) ?name ?args))

(deffunction param
  "A strategy parameter, or ?default when the strategy does not set it."
  (?name ?default)
  (bind ?v ?default)
  (do-for-fact ((?p strategy-param)) (eq ?p:name ?name) (bind ?v ?p:value))
  ?v)

(deffunction count-failure
  "Count a failure against every PDDL object of type object among ?values."
  ($?values)
  (foreach ?v ?values
    (if (any-factp ((?o domain-object)) (and (eq ?o:name ?v) (eq ?o:type object)))
      then
      (if (not (do-for-fact ((?c object-failures)) (eq ?c:object ?v)
                 (modify ?c (count (+ ?c:count 1)))))
        then (assert (object-failures (object ?v) (count 1)))))))

(deffunction goal-count
  "How many goals were formulated so far."
  ()
  (length$ (find-all-facts ((?g goal)) TRUE)))

(deffunction formulate-goal
  "Formulate a transport goal that replans goal ?replans (nil: the first)."
  (?replans)
  (assert (goal (id (next-id)) (class TRANSPORT) (mode FORMULATED) (replans ?replans))))

(deffunction path-cost
  "Navigation cost between two locations (the planner's path-length; 1 if unknown)."
  (?from ?to)
  (bind ?c 1)
  (do-for-fact ((?p path-length)) (and (eq ?p:from ?from) (eq ?p:to ?to)) (bind ?c ?p:cost))
  ?c)

(deffunction nearest-location
  "The location of $?locs nearest to ?from by path cost (nil if none; ties: first)."
  (?from $?locs)
  (bind ?best nil)
  (bind ?best-cost 0)
  (foreach ?l ?locs
    (bind ?c (path-cost ?from ?l))
    (if (or (eq ?best nil) (< ?c ?best-cost)) then (bind ?best ?l) (bind ?best-cost ?c)))
  ?best)

(deffunction robot-name
  "The robot's PDDL object (nil if none)."
  ()
  (bind ?r nil)
  (do-for-fact ((?d domain-object)) (eq ?d:type robot) (bind ?r ?d:name))
  ?r)

(deffunction gripper-name
  "The gripper's PDDL object (nil if none)."
  ()
  (bind ?g nil)
  (do-for-fact ((?d domain-object)) (eq ?d:type gripper) (bind ?g ?d:name))
  ?g)

(deffunction robot-location
  "Where the robot is believed to be (nil if unknown)."
  ()
  (bind ?r (robot-name))
  (bind ?l nil)
  (do-for-fact ((?f wm-fact)) (and (eq ?f:predicate at) (eq (nth$ 1 ?f:args) ?r))
    (bind ?l (nth$ 2 ?f:args)))
  ?l)
