;;; rules-only.clp -- expansion without a planner, in the style of the Carologistics CLIPS
;;; agents: the goal gets an incremental plan, and whenever it is idle, rules add the next
;;; action greedily from the beliefs: pick what can be picked here, stage it, drive to the
;;; nearest source while the platform has free slots, then to the nearest destination of a
;;; staged object, unstage and place (or insert). The actions go through the same generic
;;; precondition check, skill requests and effects as planned ones. A failed action just
;;; leaves the plan idle again, so the rules choose afresh (give-up-after-k.clp bounds it).
;;; Params: max-actions (bound on actions per goal, default 200).

(deffunction ro-free-slot ()
  (bind ?slot nil)
  (do-for-fact ((?s domain-object))
               (and (eq ?s:type robot-platform) (not (belief-holds occupied ?s:name)))
    (bind ?slot ?s:name))
  ?slot)

(deffunction ro-usable (?o)
  (and (not (any-factp ((?s object-status)) (eq ?s:name ?o)))
       (not (any-factp ((?t task-goal)) (or (eq ?t:achieved-by ?o)
                                             (and (eq ?t:state OPEN) (eq ?t:assigned ?o)))))
       (not (belief-holds heavy ?o))
       (not (belief-holds container ?o))))

;;; The id of an open, unassigned task goal that object ?o (on ?l) could serve, or 0.
(deffunction ro-goal-for (?o ?l)
  (bind ?id 0)
  (if (ro-usable ?o) then
    (bind ?kind nil)
    (do-for-fact ((?d domain-object)) (eq ?d:name ?o) (bind ?kind ?d:kind))
    (do-for-fact ((?t task-goal))
                 (and (eq ?t:state OPEN) (eq ?t:assigned nil) (eq ?t:object-type ?kind)
                      (or (eq ?t:obj nil) (eq ?t:obj ?o)) (neq ?t:place ?l))
      (bind ?id ?t:id)))
  ?id)

;;; A pickable object at ?l with a task goal for it, or nil.
(deffunction ro-candidate-at (?l)
  (bind ?o nil)
  (do-for-fact ((?f wm-fact))
               (and (eq ?f:predicate on) (eq (nth$ 2 ?f:args) ?l)
                    (> (ro-goal-for (nth$ 1 ?f:args) ?l) 0))
    (bind ?o (nth$ 1 ?f:args)))
  ?o)

(deffunction ro-source-locations (?here)
  (bind ?locs (create$))
  (do-for-all-facts ((?f wm-fact)) (eq ?f:predicate on)
    (bind ?l (nth$ 2 ?f:args))
    (if (and (neq ?l ?here) (not (member$ ?l ?locs))
             (> (ro-goal-for (nth$ 1 ?f:args) ?l) 0))
      then (bind ?locs (create$ ?locs ?l))))
  ?locs)

(deffunction ro-destinations (?here)
  (bind ?locs (create$))
  (do-for-all-facts ((?f wm-fact) (?t task-goal))
                    (and (eq ?f:predicate stored) (eq ?t:state OPEN)
                         (eq ?t:assigned (nth$ 1 ?f:args)))
    (if (not (member$ ?t:place ?locs)) then (bind ?locs (create$ ?locs ?t:place))))
  ?locs)

(deffunction ro-add-action (?p ?g ?name $?args)
  (bind ?id (next-id))
  (assert (plan-action (id ?id) (plan-id ?p) (goal-id ?g) (order ?id) (action-name ?name)
                       (param-values ?args))))

(deffunction ro-container-at (?l ?into)
  (bind ?h nil)
  (do-for-fact ((?d domain-object) (?f wm-fact))
               (and (eq ?f:predicate on) (eq (nth$ 1 ?f:args) ?d:name) (eq (nth$ 2 ?f:args) ?l)
                    (belief-holds container ?d:name) (or (eq ?d:name ?into) (eq ?d:kind ?into)))
    (bind ?h ?d:name))
  ?h)

(defrule ro-expand
  ?g <- (goal (id ?id) (mode SELECTED))
  =>
  (assert (plan (id (next-id)) (goal-id ?id) (incremental TRUE)))
  (modify ?g (mode EXPANDED)))

;;; ---- the plan is idle: every action FINAL or FAILED ----
(defrule ro-done
  (declare (salience 6))
  ?goal <- (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (not (task-goal (state OPEN)))
  =>
  (modify ?goal (mode FINISHED) (outcome COMPLETED)))

(defrule ro-budget-exhausted
  (declare (salience 6))
  ?goal <- (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (test (>= (length$ (find-all-facts ((?a plan-action)) (eq ?a:plan-id ?p)))
            (param max-actions 200)))
  =>
  (modify ?goal (mode FINISHED) (outcome FAILED) (message "action budget exhausted")))

(defrule ro-place-or-insert
  (declare (salience 5))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (wm-fact (predicate holding) (args ?gripper ?o))
  (wm-fact (predicate at) (args ?robot ?l))
  (task-goal (state OPEN) (assigned ?o) (place ?l) (into ?into))
  =>
  (if (eq ?into nil)
    then (ro-add-action ?p ?g place ?o ?l ?robot ?gripper)
    else (ro-add-action ?p ?g insert ?o (ro-container-at ?l ?into) ?gripper ?robot ?l)))

(defrule ro-stage
  (declare (salience 4))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (wm-fact (predicate holding) (args ?gripper ?o))
  (test (neq (ro-free-slot) nil))
  =>
  (ro-add-action ?p ?g stage ?o (ro-free-slot) ?gripper))

(defrule ro-unstage
  (declare (salience 3))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (wm-fact (predicate gripper-is-free) (args ?gripper))
  (wm-fact (predicate at) (args ?robot ?l))
  (wm-fact (predicate stored) (args ?o ?slot))
  (task-goal (state OPEN) (assigned ?o) (place ?l) (into ?into))
  =>
  ;; insert needs a perceived location, and perceiving needs a free gripper: perceive first
  (if (and (neq ?into nil) (not (belief-holds perceived ?l)))
    then (ro-add-action ?p ?g perceive_location ?l ?robot ?gripper)
    else (ro-add-action ?p ?g unstage ?o ?slot ?gripper)))

(defrule ro-pick-or-perceive
  (declare (salience 2))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (wm-fact (predicate gripper-is-free) (args ?gripper))
  (wm-fact (predicate at) (args ?robot ?l))
  (test (neq (ro-free-slot) nil))
  (test (neq (ro-candidate-at ?l) nil))
  =>
  (if (not (belief-holds perceived ?l))
    then (ro-add-action ?p ?g perceive_location ?l ?robot ?gripper)
    else
    (bind ?o (ro-candidate-at ?l))
    (do-for-fact ((?t task-goal)) (eq ?t:id (ro-goal-for ?o ?l)) (modify ?t (assigned ?o)))
    (ro-add-action ?p ?g pick ?o ?l ?robot ?gripper)))

(defrule ro-move
  "Free slots and sources left: the nearest source; otherwise the nearest destination."
  (declare (salience 1))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (wm-fact (predicate gripper-is-free) (args ?gripper))
  (wm-fact (predicate at) (args ?robot ?l))
  (test (or (and (neq (ro-free-slot) nil) (> (length$ (ro-source-locations ?l)) 0))
            (> (length$ (ro-destinations ?l)) 0)))
  =>
  (bind ?sources (if (neq (ro-free-slot) nil) then (ro-source-locations ?l) else (create$)))
  (bind ?to (if (> (length$ ?sources) 0) then (nearest-location ?l ?sources)
             else (nearest-location ?l (ro-destinations ?l))))
  (ro-add-action ?p ?g move_base_safe ?l ?to ?robot ?gripper))

(defrule ro-stuck
  (declare (salience -1))
  ?goal <- (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (task-goal (state OPEN))
  =>
  (modify ?goal (mode FINISHED) (outcome FAILED) (message "no applicable action")))

(defrule ro-failed-pick-releases-goal
  "A pick failed: its task goal is free again, so the rules may choose the object anew."
  ?pa <- (plan-action (plan-id ?p) (state EXECUTION-FAILED) (action-name pick)
                      (param-values ?o $?))
  (plan (id ?p) (incremental TRUE))
  =>
  (do-for-all-facts ((?t task-goal)) (and (eq ?t:state OPEN) (eq ?t:assigned ?o))
    (modify ?t (assigned nil)))
  (modify ?pa (state FAILED)))
