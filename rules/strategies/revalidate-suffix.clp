;;; revalidate-suffix.clp -- after every failed action or belief mismatch of a dispatched
;;; TRANSPORT plan (a SEARCH tour serves no task goal, so it has no suffix to keep valid;
;;; search.clp ends it when the object is seen), simulate the remaining plan forward from
;;; the current beliefs over the PDDL model in the fact base (Python function suffix-check,
;;; agent/kb/suffix.py: it reads the domain-precondition / domain-effect facts, the
;;; wm-facts and the plan-action facts).
;;; In this order, the first path whose simulated suffix is valid is taken:
;;;   CONTINUE    the remaining plan is still valid (a failed action is left out);
;;;   PERCEIVE    before a pick: forget that the location was perceived, perceive it again
;;;               (if the object was missed, on the hypothesis that it is still there);
;;;   RETRY       the failed action again, same arguments;
;;;   SUBSTITUTE  pick another instance of the same kind on the same table;
;;;   FETCH       go back for an object believed staged that was seen on a table;
;;;   SKIP-LOST   leave out the actions of objects now LOST, or GIVEN-UP after
;;;               give-up-after failures (give-up-after-k.clp, loaded before this file;
;;;               their task goals are unassigned: the planner could not serve them either);
;;;   REPLAN      none: the action fails (or, for a mismatch, the goal fails) and
;;;               replan-on-failure.clp (loaded before this file) replans.
;;; Every decision is a plan-repair fact (path, actions changed), counted per episode.
;;; PERCEIVE and RETRY are bounded per action by the param max-repairs (default 2).
;;; The decision waits for the sensing barrier and for the running action, if any: it is
;;; taken between actions, on the beliefs after the last skill's readings. Saliences:
;;; ?*SALIENCE-RV-...* in core/saliences.clp. A spliced action goes in before the action it
;;; repairs (rv-splice); plan-append (core/functions.clp) only appends, so it cannot.

;; after the failure of action-id (held back in PENDING until the decision) or after a
;; belief mismatch (action-id 0).
(deftemplate revalidation
  "A plan whose remaining actions must be checked."
  (slot plan-id (type INTEGER))
  (slot goal-id (type INTEGER))
  (slot action-id (type INTEGER) (default 0))
  (slot trigger (type SYMBOL) (allowed-symbols FAILURE MISMATCH))
  (slot reason (type SYMBOL) (default NONE))
  (slot ready (type SYMBOL) (allowed-symbols FALSE TRUE) (default FALSE)))

;;; ---- helpers ----

(deffunction rv-first-pending
  "The id of the PENDING action of plan ?p with the lowest order (0 if none)."
  (?p)
  (bind ?best 0)
  (bind ?best-order 0)
  (do-for-all-facts ((?a plan-action)) (and (eq ?a:plan-id ?p) (eq ?a:state PENDING))
    (if (or (= ?best 0) (< ?a:order ?best-order))
      then (bind ?best ?a:id) (bind ?best-order ?a:order)))
  ?best)

(deffunction rv-action-words
  "The grounded action ?id as a string: name and arguments."
  (?id)
  (bind ?s "")
  (do-for-fact ((?a plan-action)) (eq ?a:id ?id)
    (bind ?s (str-cat ?a:action-name " " (implode$ ?a:param-values))))
  ?s)

(deffunction rv-first-broken-pick
  "The id of the first PENDING pick of plan ?p whose object is not believed on its table (0 if none)."
  (?p)
  (bind ?best 0)
  (bind ?best-order 0)
  (do-for-all-facts ((?a plan-action))
                    (and (eq ?a:plan-id ?p) (eq ?a:state PENDING) (eq ?a:action-name pick)
                         (not (belief-holds on (nth$ 1 ?a:param-values)
                                            (nth$ 2 ?a:param-values))))
    (if (or (= ?best 0) (< ?a:order ?best-order))
      then (bind ?best ?a:id) (bind ?best-order ?a:order)))
  ?best)

;; the failed action if it is a pick, else the first broken pick of the plan (0 if none).
(deffunction rv-pick-to-repair
  "The pick a repair works on."
  (?rv-action ?p)
  (if (and (> ?rv-action 0)
           (any-factp ((?a plan-action)) (and (eq ?a:id ?rv-action) (eq ?a:action-name pick))))
    then ?rv-action
    else (rv-first-broken-pick ?p)))

(deffunction rv-action-arg
  "Argument ?k of plan action ?id (nil if none)."
  (?id ?k)
  (bind ?v nil)
  (do-for-fact ((?a plan-action)) (eq ?a:id ?id)
    (if (<= ?k (length$ ?a:param-values)) then (bind ?v (nth$ ?k ?a:param-values))))
  ?v)

(deffunction rv-attempts
  "How often plan action ?id was retried or repaired."
  (?id)
  (bind ?n 0)
  (do-for-fact ((?a plan-action)) (eq ?a:id ?id) (bind ?n ?a:attempts))
  ?n)

;; forget the perception, assume a missed object is still there, insert perceive_location
;; before the pick.
;; The perception goes in now when the robot is at the pick's table (before the plan's next
;; action: forgetting `perceived` there would break every pick at that table before ?pick),
;; else just before ?pick.
(deffunction rv-perceive-anchor
  "The plan action a new perception of pick ?pick's table goes in before."
  (?p ?pick)
  (if (eq (robot-location) (rv-action-arg ?pick 2)) then (rv-first-pending ?p) else ?pick))

(deffunction rv-perceive-edits
  "suffix-check edits for perceiving again before pick ?pick of plan ?p."
  (?p ?pick)
  (bind ?o (rv-action-arg ?pick 1))
  (bind ?l (rv-action-arg ?pick 2))
  (bind ?edits (create$ (str-cat "!perceived " ?l)))
  (if (not (belief-holds on ?o ?l)) then (bind ?edits (create$ ?edits (str-cat "+on " ?o " " ?l))))
  (create$ ?edits (str-cat "<" (rv-perceive-anchor ?p ?pick) " perceive_location " ?l " "
                           (robot-name) " " (gripper-name))))

(deffunction rv-believed-elsewhere
  "Is the object of pick ?pick believed on another location than the pick's?"
  (?pick)
  (bind ?o (rv-action-arg ?pick 1))
  (bind ?l (rv-action-arg ?pick 2))
  (any-factp ((?f wm-fact)) (and (eq ?f:predicate on) (eq (nth$ 1 ?f:args) ?o)
                                 (neq (nth$ 2 ?f:args) ?l))))

(deffunction rv-in-plan
  "Does a PENDING action of plan ?p name ?o?"
  (?p ?o)
  (any-factp ((?a plan-action)) (and (eq ?a:plan-id ?p) (eq ?a:state PENDING)
                                     (member$ ?o ?a:param-values))))

(deffunction rv-spare-instance
  "Another usable instance of the kind of pick ?pick's object, on the same table, that no open task goal and no remaining action uses (nil if none)."
  (?p ?pick)
  (bind ?o (rv-action-arg ?pick 1))
  (bind ?l (rv-action-arg ?pick 2))
  (bind ?kind nil)
  (do-for-fact ((?d domain-object)) (eq ?d:name ?o) (bind ?kind ?d:kind))
  (bind ?spare nil)
  (do-for-fact ((?d domain-object))
               (and (neq ?d:name ?o) (eq ?d:kind ?kind) (belief-holds on ?d:name ?l)
                    (not (any-factp ((?s object-status)) (eq ?s:name ?d:name)))
                    (not (any-factp ((?t task-goal))
                                    (or (eq ?t:achieved-by ?d:name)
                                        (and (eq ?t:state OPEN) (eq ?t:assigned ?d:name)))))
                    (not (rv-in-plan ?p ?d:name)))
    (bind ?spare ?d:name))
  ?spare)

(deffunction rv-fetch-target
  "The first PENDING unstage of plan ?p whose object is not on the platform but believed on a table, as (action-id object slot table); empty if none."
  (?p)
  (bind ?out (create$))
  (do-for-all-facts ((?a plan-action) (?f wm-fact))
                    (and (eq ?a:plan-id ?p) (eq ?a:state PENDING) (eq ?a:action-name unstage)
                         (not (belief-holds stored (nth$ 1 ?a:param-values)
                                            (nth$ 2 ?a:param-values)))
                         (eq ?f:predicate on) (eq (nth$ 1 ?f:args) (nth$ 1 ?a:param-values)))
    (if (= (length$ ?out) 0)
      then (bind ?out (create$ ?a:id (nth$ 1 ?a:param-values) (nth$ 2 ?a:param-values)
                               (nth$ 2 ?f:args)))))
  ?out)

;; ?o ?slot ?table), returning to where the robot is: one string per action.
(deffunction rv-fetch-actions
  "The detour that fetches object ?o from ?table back onto platform slot ?slot (\$?spec."
  ($?spec)
  (bind ?o (nth$ 1 ?spec))
  (bind ?slot (nth$ 2 ?spec))
  (bind ?table (nth$ 3 ?spec))
  (bind ?r (robot-name))
  (bind ?g (gripper-name))
  (bind ?here (robot-location))
  (bind ?out (create$))
  (if (neq ?here ?table) then
    (bind ?out (create$ (str-cat "move_base_safe " ?here " " ?table " " ?r " " ?g))))
  (if (or (neq ?here ?table) (not (belief-holds perceived ?table))) then
    (bind ?out (create$ ?out (str-cat "perceive_location " ?table " " ?r " " ?g))))
  (bind ?out (create$ ?out (str-cat "pick " ?o " " ?table " " ?r " " ?g)
                      (str-cat "stage " ?o " " ?slot " " ?g)))
  (if (neq ?here ?table) then
    (bind ?out (create$ ?out (str-cat "move_base_safe " ?table " " ?here " " ?r " " ?g))))
  ?out)

(deffunction rv-before
  "suffix-check insertion edits: every action of $?actions before plan action ?anchor."
  (?anchor $?actions)
  (bind ?out (create$))
  (foreach ?a ?actions (bind ?out (create$ ?out (str-cat "<" ?anchor " " ?a))))
  ?out)

;; A LOST object believed staged or held was seen again (its actions still serve); a GIVEN-UP
;; one (give-up-after-k.clp) stays where it is, on the platform too, unless it is held.
(deffunction rv-lost-actions
  "Ids of the PENDING actions of plan ?p that name an object now LOST (neither held nor staged) or GIVEN-UP (not held)."
  (?p)
  (bind ?out (create$))
  (do-for-all-facts ((?a plan-action)) (and (eq ?a:plan-id ?p) (eq ?a:state PENDING))
    (foreach ?v ?a:param-values
      (if (and (any-factp ((?s object-status))
                          (and (eq ?s:name ?v)
                               (or (eq ?s:status GIVEN-UP)
                                   (not (any-factp ((?f wm-fact))
                                                   (and (eq ?f:predicate stored)
                                                        (member$ ?v ?f:args)))))))
               (not (any-factp ((?f wm-fact))
                               (and (eq ?f:predicate holding) (member$ ?v ?f:args))))
               (not (member$ ?a:id ?out)))
        then (bind ?out (create$ ?out ?a:id)))))
  ?out)

(deffunction rv-skip-edits
  "suffix-check edits that leave out the plan actions $?ids."
  ($?ids)
  (bind ?out (create$))
  (foreach ?i ?ids (bind ?out (create$ ?out (str-cat "-" ?i))))
  ?out)

;;; ---- applying a decision ----

(deffunction rv-splice
  "Insert the grounded action ?words (\"name a b\") into ?anchor's plan, just before ?anchor and after anything already before it."
  (?anchor ?words)
  (bind ?p 0) (bind ?g 0) (bind ?o 0)
  (do-for-fact ((?a plan-action)) (eq ?a:id ?anchor)
    (bind ?p ?a:plan-id) (bind ?g ?a:goal-id) (bind ?o ?a:order))
  (bind ?lo (- ?o 1))
  (do-for-all-facts ((?a plan-action)) (and (eq ?a:plan-id ?p) (< ?a:order ?o) (> ?a:order ?lo))
    (bind ?lo ?a:order))
  (bind ?parts (explode$ ?words))
  (assert (plan-action (id (next-id)) (plan-id ?p) (goal-id ?g) (order (/ (+ ?lo ?o) 2))
                       (action-name (nth$ 1 ?parts)) (param-values (rest$ ?parts)))))

(deffunction rv-remove
  "Take plan action ?id and its grounded preconditions out of its plan."
  (?id)
  (do-for-all-facts ((?c pa-precondition)) (eq ?c:action-id ?id) (retract ?c))
  (do-for-all-facts ((?a plan-action)) (eq ?a:id ?id) (retract ?a)))

(deffunction rv-rename
  "Replace ?old by ?new in the PENDING actions of plan ?p (regrounded) and in task goals."
  (?p ?old ?new)
  (do-for-all-facts ((?a plan-action))
                    (and (eq ?a:plan-id ?p) (eq ?a:state PENDING) (member$ ?old ?a:param-values))
    (bind ?id ?a:id)
    (do-for-all-facts ((?c pa-precondition)) (eq ?c:action-id ?id) (retract ?c))
    (bind ?vals (create$))
    (foreach ?v ?a:param-values (bind ?vals (create$ ?vals (if (eq ?v ?old) then ?new else ?v))))
    (modify ?a (param-values ?vals) (grounded FALSE)))
  (do-for-all-facts ((?t task-goal)) (and (eq ?t:state OPEN) (eq ?t:assigned ?old))
    (modify ?t (assigned ?new))))

(deffunction rv-decide
  "Record the path taken for revalidation ?rv (a plan-repair fact) and retract ?rv."
  (?rv ?path ?changed ?detail)
  (bind ?p (fact-slot-value ?rv plan-id))
  (bind ?g (fact-slot-value ?rv goal-id))
  (bind ?a (fact-slot-value ?rv action-id))
  (bind ?t (fact-slot-value ?rv trigger))
  (log-info "revalidate-suffix: " ?t " " (rv-action-words ?a) " -> " ?path
            (if (neq ?detail "") then (str-cat ": " ?detail) else ""))
  (assert (plan-repair (id (next-id)) (goal-id ?g) (plan-id ?p) (trigger ?t) (action-id ?a)
                       (path ?path) (changed ?changed) (detail ?detail)))
  (retract ?rv))

(deffunction rv-bump
  "Count one more repair attempt of plan action ?id."
  (?id)
  (do-for-fact ((?a plan-action)) (eq ?a:id ?id) (modify ?a (attempts (+ ?a:attempts 1)))))

;;; ---- taking failures and mismatches ----

(defrule rv-claim-failure
  "A plan action failed: hold it back in PENDING and revalidate once the readings are in."
  (declare (salience ?*SALIENCE-RV-CLAIM*))
  ?pa <- (plan-action (id ?id) (plan-id ?p) (goal-id ?g) (state EXECUTION-FAILED)
                      (failure-reason ?why))
  (plan (id ?p) (incremental FALSE))
  (goal (id ?g) (class TRANSPORT))
  =>
  (do-for-all-facts ((?r revalidation)) (eq ?r:plan-id ?p) (retract ?r))
  (modify ?pa (state PENDING))
  (assert (revalidation (plan-id ?p) (goal-id ?g) (action-id ?id) (trigger FAILURE)
                        (reason ?why))))

;; revalidate its remaining actions (one revalidation per plan covers every mismatch of
;; the same readings).
(defrule rv-claim-mismatch
  "An observation removed a belief while a plan is dispatched."
  (declare (salience ?*SALIENCE-RV-CLAIM*))
  ?m <- (belief-mismatch (handled FALSE) (goal-id ?g))
  (goal (id ?g) (mode DISPATCHED) (class TRANSPORT))
  (plan (id ?p) (goal-id ?g) (incremental FALSE))
  =>
  (modify ?m (handled TRUE))
  (if (not (any-factp ((?r revalidation)) (eq ?r:plan-id ?p)))
    then (assert (revalidation (plan-id ?p) (goal-id ?g) (trigger MISMATCH)))))

(defrule rv-claim-found
  "Perception saw a LOST object again: the beliefs gain it, which may open a repair (FETCH)."
  (declare (salience ?*SALIENCE-RV-FOUND*))
  (observation (kind objects-at) (objects $? ?o $?))
  (object-status (name ?o) (status LOST))
  (goal (id ?g) (mode DISPATCHED) (class TRANSPORT))
  (plan (id ?p) (goal-id ?g) (incremental FALSE))
  (not (revalidation (plan-id ?p)))
  =>
  (assert (revalidation (plan-id ?p) (goal-id ?g) (trigger MISMATCH))))

;;; ---- the decision, on the beliefs after the readings (no sensing-pending) ----

;; The claims fire before the task-goal bookkeeping (release an unusable object's task goal,
;; decide achievability), and a rule's test CEs are evaluated only when its patterns change:
;; deciding on the claim itself would simulate the suffix against task goals that are about
;; to change. rv-ready fires once everything above ?*SALIENCE-RV-READY* has settled; the
;; decisions match the ready revalidation, so their tests see the settled fact base.
(defrule rv-ready
  "The beliefs and task goals have settled after a claim: the revalidation can be decided."
  (declare (salience ?*SALIENCE-RV-READY*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready FALSE))
  =>
  (modify ?rv (ready TRUE)))

(defrule rv-nothing-left
  "A mismatch after the plan's last action: nothing to revalidate, the goal completes."
  (declare (salience ?*SALIENCE-RV-NOTHING-LEFT*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p) (trigger MISMATCH))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  (not (plan-action (plan-id ?p) (state PENDING)))
  =>
  (retract ?rv))

(defrule rv-continue
  "The remaining plan (without the failed action) is still valid: carry on."
  (declare (salience ?*SALIENCE-RV-CONTINUE*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p) (action-id ?a))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  (test (> (rv-first-pending ?p) 0))
  (test (eq (suffix-check ?p (if (> ?a 0) then (str-cat "-" ?a) else (create$))) ""))
  =>
  (if (> ?a 0) then (rv-remove ?a))
  (rv-decide ?rv CONTINUE (if (> ?a 0) then 1 else 0) ""))

(defrule rv-keep-plan-on-moved
  "A sighting moved an object the plan picks elsewhere: keep the plan, perceiving there decides."
  ;; Misclassification makes such sightings common: another object seen as this one's type
  ;; maps onto it. The plan goes on as if the object were still where it was believed; the
  ;; perception at that table confirms it (the monitor moves the belief back) or misses it
  ;; (a MISSING mismatch, revalidated again). Replanning on the sighting instead sends the
  ;; robot to pick whatever was misclassified.
  (declare (salience ?*SALIENCE-RV-KEEP-PLAN*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p) (trigger MISMATCH))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  (belief-mismatch (kind MOVED) (predicate on) (args ?o ?old))
  (plan-action (plan-id ?p) (state PENDING) (action-name pick) (param-values ?o ?old $?))
  (wm-fact (predicate on) (args ?o ?new&~?old))
  (test (eq (suffix-check ?p (str-cat "+on " ?o " " ?old) (str-cat "!on " ?o " " ?new)) ""))
  =>
  (rv-decide ?rv CONTINUE 0 (str-cat "kept the plan: " ?o " expected on " ?old
                                     ", the sighting on " ?new " is not trusted")))

(defrule rv-perceive-before-pick
  "Perceive the pick's table again first (the object may have been missed or moved a little), then pick."
  (declare (salience ?*SALIENCE-RV-PERCEIVE*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p) (action-id ?a) (reason ~GRIPPER_NOT_FREE))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  (test (> (rv-pick-to-repair ?a ?p) 0))
  (test (< (rv-attempts (rv-pick-to-repair ?a ?p)) (param max-repairs 2)))
  ;; seen on another table (and, after rv-keep-plan-on-moved, not found here): no
  ;; hypothesis that it is still here; the planner fetches it where it was seen
  (test (not (rv-believed-elsewhere (rv-pick-to-repair ?a ?p))))
  (test (eq (suffix-check ?p (rv-perceive-edits ?p (rv-pick-to-repair ?a ?p))) ""))
  =>
  (bind ?pick (rv-pick-to-repair ?a ?p))
  (bind ?l (rv-action-arg ?pick 2))
  (bind ?anchor (rv-perceive-anchor ?p ?pick))
  (belief-remove perceived ?l)
  (rv-splice ?anchor (str-cat "perceive_location " ?l " " (robot-name) " " (gripper-name)))
  (rv-bump ?pick)
  (rv-decide ?rv PERCEIVE 1 (str-cat "perceive " ?l " before " (rv-action-words ?pick))))

(defrule rv-retry
  "The failed action can run again with the same arguments and the plan stays valid."
  (declare (salience ?*SALIENCE-RV-RETRY*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p) (action-id ?a&:(> ?a 0)) (trigger FAILURE)
                       (reason ~GRIPPER_NOT_FREE))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  (test (< (rv-attempts ?a) (param max-repairs 2)))
  (test (eq (suffix-check ?p (create$)) ""))
  =>
  (rv-bump ?a)
  (rv-decide ?rv RETRY 0 ""))

(defrule rv-substitute
  "Pick another instance of the same kind from the same table instead."
  (declare (salience ?*SALIENCE-RV-SUBSTITUTE*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p) (action-id ?a))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  (test (> (rv-pick-to-repair ?a ?p) 0))
  (test (neq (rv-spare-instance ?p (rv-pick-to-repair ?a ?p)) nil))
  (test (eq (suffix-check ?p (str-cat "=" (rv-action-arg (rv-pick-to-repair ?a ?p) 1) " "
                                      (rv-spare-instance ?p (rv-pick-to-repair ?a ?p))))
            ""))
  =>
  (bind ?pick (rv-pick-to-repair ?a ?p))
  (bind ?old (rv-action-arg ?pick 1))
  (bind ?new (rv-spare-instance ?p ?pick))
  (bind ?n (length$ (find-all-facts ((?x plan-action))
                                    (and (eq ?x:plan-id ?p) (eq ?x:state PENDING)
                                         (member$ ?old ?x:param-values)))))
  (rv-rename ?p ?old ?new)
  (rv-decide ?rv SUBSTITUTE (* 2 ?n) (str-cat ?new " for " ?old)))

(defrule rv-fetch
  "An object the plan will unstage was seen on a table: go back for it, then carry on."
  (declare (salience ?*SALIENCE-RV-FETCH*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  (test (> (length$ (rv-fetch-target ?p)) 0))
  (test (eq (suffix-check ?p (rv-before (rv-first-pending ?p)
                                        (rv-fetch-actions (rest$ (rv-fetch-target ?p)))))
            ""))
  =>
  (bind ?target (rv-fetch-target ?p))
  (bind ?actions (rv-fetch-actions (rest$ ?target)))
  (bind ?anchor (rv-first-pending ?p))
  (foreach ?w ?actions (rv-splice ?anchor ?w))
  (rv-decide ?rv FETCH (length$ ?actions)
             (str-cat "fetch " (nth$ 2 ?target) " from " (nth$ 4 ?target))))

;; the rest of the plan still serves the other task goals.
(defrule rv-skip-lost
  "Leave out the actions of objects now LOST."
  (declare (salience ?*SALIENCE-RV-SKIP-LOST*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  (test (> (length$ (rv-lost-actions ?p)) 0))
  (test (eq (suffix-check ?p (rv-skip-edits (rv-lost-actions ?p))) ""))
  =>
  (bind ?ids (rv-lost-actions ?p))
  (foreach ?i ?ids (rv-remove ?i))
  (rv-decide ?rv SKIP-LOST (length$ ?ids) (str-cat "left out " (length$ ?ids) " actions")))

(defrule rv-replan
  "No local repair makes the remaining plan valid: fail it, replan-on-failure replans."
  (declare (salience ?*SALIENCE-RV-REPLAN*))
  (not (sensing-pending))
  ?rv <- (revalidation (ready TRUE) (plan-id ?p) (goal-id ?g) (action-id ?a) (trigger ?t) (reason ?why))
  (not (plan-action (plan-id ?p) (state WAITING|RUNNING|EXECUTION-SUCCEEDED|EFFECTS-APPLIED)))
  ?goal <- (goal (id ?g) (mode DISPATCHED))
  =>
  (bind ?msg (suffix-check ?p (if (> ?a 0) then (str-cat "-" ?a) else (create$))))
  (if (> ?a 0)
    then (do-for-fact ((?x plan-action)) (eq ?x:id ?a)
           (modify ?x (state FAILED) (failure-reason ?why)))
    else (modify ?goal (mode FINISHED) (outcome FAILED)
                 (message (str-cat "remaining plan invalid: " ?msg))))
  (rv-decide ?rv REPLAN 0 ?msg))

(defrule rv-stale
  "The plan's goal is no longer dispatched: nothing to decide."
  (declare (salience ?*SALIENCE-RV-REPLAN*))
  ?rv <- (revalidation (goal-id ?g))
  (not (goal (id ?g) (mode DISPATCHED)))
  =>
  (retract ?rv))
