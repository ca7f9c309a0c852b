;;; functions.clp -- helpers the core and strategy rules share (loaded after templates).
;;; Python functions (registered by agent/kb/gateway.py, one list): next-id, plan-goal,
;;; log-info, now.

;;; Replace parameter indices in ?args by the values of ?values; keep constants.
(deffunction ground-args (?values ?args)
  (bind ?out (create$))
  (foreach ?a ?args
    (if (integerp ?a)
      then (bind ?out (create$ ?out (nth$ ?a ?values)))
      else (bind ?out (create$ ?out ?a))))
  ?out)

;;; Is the atom believed?
(deffunction belief-holds (?pred $?args)
  (any-factp ((?f wm-fact)) (and (eq ?f:predicate ?pred) (eq ?f:args ?args))))

(deffunction belief-add (?pred $?args)
  (if (not (belief-holds ?pred ?args))
    then (assert (wm-fact (predicate ?pred) (args ?args)))))

(deffunction belief-remove (?pred $?args)
  (do-for-all-facts ((?f wm-fact)) (and (eq ?f:predicate ?pred) (eq ?f:args ?args))
    (retract ?f)))

;;; Apply the effects of a grounded action: deletes first, then adds (PDDL semantics).
(deffunction apply-effects (?op $?values)
  (do-for-all-facts ((?e domain-effect)) (and (eq ?e:operator ?op) (eq ?e:negated TRUE))
    (belief-remove ?e:predicate (ground-args ?values ?e:args)))
  (do-for-all-facts ((?e domain-effect)) (and (eq ?e:operator ?op) (eq ?e:negated FALSE))
    (belief-add ?e:predicate (ground-args ?values ?e:args))))

;;; Assert the grounded preconditions of plan action ?id.
(deffunction ground-preconditions (?id ?op $?values)
  (do-for-all-facts ((?p domain-precondition)) (eq ?p:operator ?op)
    (assert (pa-precondition (action-id ?id) (predicate ?p:predicate)
                             (args (ground-args ?values ?p:args)) (negated ?p:negated)))))

;;; The first grounded precondition of ?id that does not hold, as a string ("" if all hold).
(deffunction violated-precondition (?id)
  (bind ?msg "")
  (do-for-all-facts ((?p pa-precondition)) (eq ?p:action-id ?id)
    (bind ?holds (belief-holds ?p:predicate ?p:args))
    (if (and (eq ?msg "") (or (and (eq ?p:negated FALSE) (not ?holds))
                              (and (eq ?p:negated TRUE) ?holds)))
      then (bind ?msg (str-cat (if (eq ?p:negated TRUE) then "(not " else "(")
                               ?p:predicate " " (implode$ ?p:args) ")"))))
  ?msg)

;;; A strategy parameter, or ?default when the strategy does not set it.
(deffunction param (?name ?default)
  (bind ?v ?default)
  (do-for-fact ((?p strategy-param)) (eq ?p:name ?name) (bind ?v ?p:value))
  ?v)

;;; Count a failure against every PDDL object of type `object` among ?values.
(deffunction count-failure ($?values)
  (foreach ?v ?values
    (if (any-factp ((?o domain-object)) (and (eq ?o:name ?v) (eq ?o:type object)))
      then
      (if (not (do-for-fact ((?c object-failures)) (eq ?c:object ?v)
                 (modify ?c (count (+ ?c:count 1)))))
        then (assert (object-failures (object ?v) (count 1)))))))

(deffunction goal-count ()
  (length$ (find-all-facts ((?g goal)) TRUE)))

;;; Formulate a new transport goal (a replan when ?parent is a goal id).
(deffunction formulate-goal (?parent)
  (assert (goal (id (next-id)) (class TRANSPORT) (mode FORMULATED) (parent ?parent))))

;;; Navigation cost between two locations (the planner's path-length; 1 if unknown).
(deffunction path-cost (?from ?to)
  (bind ?c 1)
  (do-for-fact ((?p path-length)) (and (eq ?p:from ?from) (eq ?p:to ?to)) (bind ?c ?p:cost))
  ?c)

;;; The location of $?locs nearest to ?from by path cost (nil if none; ties: first listed).
(deffunction nearest-location (?from $?locs)
  (bind ?best nil)
  (bind ?best-cost 0)
  (foreach ?l ?locs
    (bind ?c (path-cost ?from ?l))
    (if (or (eq ?best nil) (< ?c ?best-cost)) then (bind ?best ?l) (bind ?best-cost ?c)))
  ?best)

;;; The robot and gripper objects, and where the robot is believed to be (nil if unknown).
(deffunction robot-name ()
  (bind ?r nil)
  (do-for-fact ((?d domain-object)) (eq ?d:type robot) (bind ?r ?d:name))
  ?r)

(deffunction gripper-name ()
  (bind ?g nil)
  (do-for-fact ((?d domain-object)) (eq ?d:type gripper) (bind ?g ?d:name))
  ?g)

(deffunction robot-location ()
  (bind ?r (robot-name))
  (bind ?l nil)
  (do-for-fact ((?f wm-fact)) (and (eq ?f:predicate at) (eq (nth$ 1 ?f:args) ?r))
    (bind ?l (nth$ 2 ?f:args)))
  ?l)
