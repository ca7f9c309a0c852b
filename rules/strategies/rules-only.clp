;;; rules-only.clp -- expansion without a planner, in the style of the Carologistics CLIPS
;;; agents: the goal gets an incremental plan, and whenever it is idle, rules add the next
;;; action greedily from the beliefs: pick what can be picked here, stage it, drive to the
;;; nearest source while the platform has free slots, then to the nearest destination of a
;;; staged object, unstage and place (or insert). The actions go through the same generic
;;; precondition check, skill requests and effects as planned ones. A failed action just
;;; leaves the plan idle again, so the rules choose afresh (give-up-after-k.clp bounds it).
;;; Params: max-actions (bound on actions per goal, default 200).

(deffunction ro-free-slot
  "A platform slot not believed occupied (nil if none)."
  ()
  (bind ?slot nil)
  (do-for-fact ((?s domain-object))
               (and (eq ?s:type robot-platform) (not (belief-holds occupied ?s:name)))
    (bind ?slot ?s:name))
  ?slot)

(deffunction ro-usable
  "Is ?o free to choose: no status, no task goal holds it, not heavy, no container?"
  (?o)
  (and (not (any-factp ((?s object-status)) (eq ?s:name ?o)))
       (not (any-factp ((?t task-goal)) (or (eq ?t:achieved-by ?o)
                                             (and (eq ?t:state OPEN) (eq ?t:assigned ?o)))))
       (not (belief-holds heavy ?o))
       (not (belief-holds container ?o))))

(deffunction ro-goal-for
  "The id of an open, unassigned task goal object ?o (on ?l) could serve, or 0."
  (?o ?l)
  (bind ?id 0)
  (if (ro-usable ?o) then
    (bind ?kind nil)
    (do-for-fact ((?d domain-object)) (eq ?d:name ?o) (bind ?kind ?d:kind))
    (do-for-fact ((?t task-goal))
                 (and (eq ?t:state OPEN) (eq ?t:assigned nil) (eq ?t:object-type ?kind)
                      (or (eq ?t:obj nil) (eq ?t:obj ?o)) (neq ?t:place ?l))
      (bind ?id ?t:id)))
  ?id)

(deffunction ro-candidate-at
  "A pickable object at ?l with a task goal for it, or nil."
  (?l)
  (bind ?o nil)
  (do-for-fact ((?f wm-fact))
               (and (eq ?f:predicate on) (eq (nth$ 2 ?f:args) ?l)
                    (> (ro-goal-for (nth$ 1 ?f:args) ?l) 0))
    (bind ?o (nth$ 1 ?f:args)))
  ?o)

(deffunction ro-source-locations
  "Locations other than ?here with an object some open task goal could use."
  (?here)
  (bind ?locs (create$))
  (do-for-all-facts ((?f wm-fact)) (eq ?f:predicate on)
    (bind ?l (nth$ 2 ?f:args))
    (if (and (neq ?l ?here) (not (member$ ?l ?locs))
             (> (ro-goal-for (nth$ 1 ?f:args) ?l) 0))
      then (bind ?locs (create$ ?locs ?l))))
  ?locs)

(deffunction ro-destinations
  "The places of open task goals assigned to a staged object."
  (?here)
  (bind ?locs (create$))
  (do-for-all-facts ((?f wm-fact) (?t task-goal))
                    (and (eq ?f:predicate stored) (eq ?t:state OPEN)
                         (eq ?t:assigned (nth$ 1 ?f:args)))
    (if (not (member$ ?t:place ?locs)) then (bind ?locs (create$ ?locs ?t:place))))
  ?locs)

(deffunction ro-container-at
  "A container at ?l that is ?into or of kind ?into (nil if none)."
  (?l ?into)
  (bind ?h nil)
  (do-for-fact ((?d domain-object) (?f wm-fact))
               (and (eq ?f:predicate on) (eq (nth$ 1 ?f:args) ?d:name) (eq (nth$ 2 ?f:args) ?l)
                    (belief-holds container ?d:name) (or (eq ?d:name ?into) (eq ?d:kind ?into)))
    (bind ?h ?d:name))
  ?h)

(defrule ro-expand
  "A SELECTED goal gets an empty incremental plan; the rules below add its actions."
  ?g <- (goal (id ?id) (mode SELECTED))
  =>
  (assert (plan (id (next-id)) (goal-id ?id) (incremental TRUE)))
  (modify ?g (mode EXPANDED)))

;;; ---- the plan is idle: every action FINAL or FAILED ----
(defrule ro-done
  "The plan is idle and no task goal is open: the goal COMPLETED."
  (declare (salience ?*SALIENCE-GOAL-PROGRESS*))
  ?goal <- (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (not (task-goal (state OPEN)))
  =>
  (modify ?goal (mode FINISHED) (outcome COMPLETED)))

(defrule ro-budget-exhausted
  "The idle plan has max-actions actions already: the goal FAILED."
  (declare (salience ?*SALIENCE-GOAL-PROGRESS*))
  ?goal <- (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (test (>= (length$ (find-all-facts ((?a plan-action)) (eq ?a:plan-id ?p)))
            (param max-actions 200)))
  =>
  (modify ?goal (mode FINISHED) (outcome FAILED) (message "action budget exhausted")))

(defrule ro-place-or-insert
  "Holding an object at its task goal's place: place it (or insert it into the container)."
  (declare (salience ?*SALIENCE-RO-PLACE*))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (wm-fact (predicate holding) (args ?gripper ?o))
  (wm-fact (predicate at) (args ?robot ?l))
  (task-goal (state OPEN) (assigned ?o) (place ?l) (into ?into))
  =>
  (if (eq ?into nil)
    then (plan-append ?p place ?o ?l ?robot ?gripper)
    else (plan-append ?p insert ?o (ro-container-at ?l ?into) ?gripper ?robot ?l)))

(defrule ro-stage
  "Holding an object elsewhere with a free slot: stage it on the platform."
  (declare (salience ?*SALIENCE-RO-STAGE*))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (wm-fact (predicate holding) (args ?gripper ?o))
  (test (neq (ro-free-slot) nil))
  =>
  (plan-append ?p stage ?o (ro-free-slot) ?gripper))

(defrule ro-unstage
  "At a staged object's destination with a free gripper: unstage it (perceive first to insert)."
  (declare (salience ?*SALIENCE-RO-UNSTAGE*))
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
    then (plan-append ?p perceive_location ?l ?robot ?gripper)
    else (plan-append ?p unstage ?o ?slot ?gripper)))

(defrule ro-pick-or-perceive
  "A wanted object here and a free slot: perceive the location, then pick the object."
  (declare (salience ?*SALIENCE-RO-PICK*))
  (goal (id ?g) (mode DISPATCHED))
  (plan (id ?p) (goal-id ?g) (incremental TRUE))
  (not (plan-action (plan-id ?p) (state ~FINAL&~FAILED)))
  (wm-fact (predicate gripper-is-free) (args ?gripper))
  (wm-fact (predicate at) (args ?robot ?l))
  (test (neq (ro-free-slot) nil))
  (test (neq (ro-candidate-at ?l) nil))
  =>
  (if (not (belief-holds perceived ?l))
    then (plan-append ?p perceive_location ?l ?robot ?gripper)
    else
    (bind ?o (ro-candidate-at ?l))
    (do-for-fact ((?t task-goal)) (eq ?t:id (ro-goal-for ?o ?l)) (modify ?t (assigned ?o)))
    (plan-append ?p pick ?o ?l ?robot ?gripper)))

(defrule ro-move
  "Free slots and sources left: the nearest source; otherwise the nearest destination."
  (declare (salience ?*SALIENCE-RO-MOVE*))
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
  (plan-append ?p move_base_safe ?l ?to ?robot ?gripper))

(defrule ro-stuck
  "The plan is idle, task goals are open and no rule adds an action: the goal FAILED."
  (declare (salience ?*SALIENCE-RO-STUCK*))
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
