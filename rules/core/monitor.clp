;;; monitor.clp -- observations against beliefs. An observation is the truth: a belief it
;;; contradicts is removed (and replaced when the object was seen elsewhere), a
;;; belief-mismatch fact records what changed; recovery rules decide what it means.

(deffunction dispatched-goal
  "The id of the DISPATCHED goal (nil if none)."
  ()
  (bind ?id nil)
  (do-for-fact ((?g goal)) (eq ?g:mode DISPATCHED) (bind ?id ?g:id))
  ?id)

(deffunction mark-lost
  "Mark object ?o LOST unless it has a status already."
  (?o)
  (if (not (any-factp ((?s object-status)) (eq ?s:name ?o)))
    then (assert (object-status (name ?o) (status LOST)))))

(defrule monitor-platform-missing
  "The platform reading lacks an object believed stored: it is MISSING and LOST."
  (declare (salience ?*SALIENCE-MONITOR*))
  (observation (kind platform-contents) (objects $?seen))
  ?s <- (wm-fact (predicate stored) (args ?o ?slot))
  (test (not (member$ ?o ?seen)))
  =>
  (retract ?s)
  (belief-remove occupied ?slot)
  (assert (belief-mismatch (id (next-id)) (kind MISSING) (predicate stored) (args ?o ?slot)
                           (goal-id (dispatched-goal))))
  (mark-lost ?o))

(defrule monitor-gripper-empty
  "The grasp monitor reads an empty gripper where the beliefs hold an object."
  (declare (salience ?*SALIENCE-MONITOR*))
  (observation (kind gripper-contents) (objects $?held))
  ?h <- (wm-fact (predicate holding) (args ?g ?o))
  (test (not (member$ ?o ?held)))
  =>
  (retract ?h)
  (belief-add gripper-is-free ?g)
  (assert (belief-mismatch (id (next-id)) (kind MISSING) (predicate holding) (args ?g ?o)
                           (goal-id (dispatched-goal))))
  (mark-lost ?o))

(defrule monitor-gripper-holds-another
  "The grasp monitor reads an object held that the beliefs do not: believe it held, MOVED."
  ;; A pick took another object than believed (perception had misclassified it), or the
  ;; beliefs held nothing: the gripper is not free, and where the held instance was
  ;; believed to be it is MOVED (agent/kb/observe.py names the instance by type).
  (declare (salience ?*SALIENCE-MONITOR*))
  (observation (kind gripper-contents) (objects ?o))
  ;; after monitor-gripper-empty took the believed-held object out of the gripper
  (not (wm-fact (predicate holding)))
  ?free <- (wm-fact (predicate gripper-is-free) (args ?g))
  =>
  (retract ?free)
  (do-for-all-facts ((?w wm-fact)) (and (eq ?w:predicate on) (eq (nth$ 1 ?w:args) ?o))
    (assert (belief-mismatch (id (next-id)) (kind MOVED) (predicate on) (args ?w:args)
                             (goal-id (dispatched-goal))))
    (retract ?w))
  (do-for-all-facts ((?s object-status)) (and (eq ?s:name ?o) (eq ?s:status LOST))
    (retract ?s))
  (belief-add holding ?g ?o)
  ;; The object believed held (monitor-gripper-empty made it LOST) was never picked: it was
  ;; last believed on the table here, and is MISSING there, so the search may look for it.
  (do-for-all-facts ((?m belief-mismatch) (?w wm-fact) (?s object-status))
                    (and (eq ?m:kind MISSING) (eq ?m:predicate holding) (not ?m:handled)
                         (eq (nth$ 1 ?m:args) ?g) (neq (nth$ 2 ?m:args) ?o)
                         (eq ?w:predicate at) (eq ?s:name (nth$ 2 ?m:args))
                         (eq ?s:status LOST))
    (assert (belief-mismatch (id (next-id)) (kind MISSING) (predicate on)
                             (args (nth$ 2 ?m:args) (nth$ 2 ?w:args))
                             (goal-id (dispatched-goal))))))

(defrule monitor-object-not-seen
  "Perception at a location misses an object believed on it: MISSING and LOST."
  (declare (salience ?*SALIENCE-MONITOR*))
  (observation (kind objects-at) (location ?l) (objects $?seen))
  ?b <- (wm-fact (predicate on) (args ?o ?l))
  (test (not (member$ ?o ?seen)))
  (not (wm-fact (predicate in) (args ?o ?)))
  =>
  (retract ?b)
  (assert (belief-mismatch (id (next-id)) (kind MISSING) (predicate on) (args ?o ?l)
                           (goal-id (dispatched-goal))))
  (mark-lost ?o))

(defrule monitor-object-seen-elsewhere
  "Perception sees an object at another location than believed: it MOVED."
  (declare (salience ?*SALIENCE-MONITOR*))
  (observation (kind objects-at) (location ?l) (objects $? ?o $?))
  ?b <- (wm-fact (predicate on) (args ?o ?l2&~?l))
  =>
  (retract ?b)
  (belief-add on ?o ?l)
  (assert (belief-mismatch (id (next-id)) (kind MOVED) (predicate on) (args ?o ?l2)
                           (goal-id (dispatched-goal)))))

(defrule monitor-lost-object-found
  "Perception sees a LOST object: believe it on that location again."
  (declare (salience ?*SALIENCE-MONITOR*))
  (observation (kind objects-at) (location ?l) (objects $? ?o $?))
  ?s <- (object-status (name ?o) (status LOST))
  (not (wm-fact (predicate on|stored) (args ?o ?)))
  (not (wm-fact (predicate holding) (args ? ?o)))
  =>
  (retract ?s)
  (belief-add on ?o ?l))

(defrule monitor-slot-occupied
  "A stage failed because the platform monitor saw its slot taken: believe the slot occupied."
  ;; The platform reading names the objects on the platform, not their slots, so an object
  ;; that slid back into a slot after it was missed there is not believed again; the stage
  ;; skill's check names the slot. agent/kb/snapshot.py: planning_world leaves a slot that is
  ;; occupied by nothing believed stored out of the platform the planner plans with.
  (declare (salience ?*SALIENCE-MONITOR*))
  (plan-action (state EXECUTION-FAILED) (action-name stage) (failure-reason SLOT_OCCUPIED)
               (param-values ? ?slot ?))
  (not (wm-fact (predicate occupied) (args ?slot)))
  =>
  (belief-add occupied ?slot))

;;; plan-action is EXECUTION-FAILED only until the strategy's rules move it on, so a
;;; perceived fact asserted by a later perception never meets it here again.
(defrule monitor-pick-failed-perception-stale
  "A pick lost its object, did not find it or closed on nothing: the table's sighting is stale."
  ;; The object slipped back onto the table (or off it) somewhere else than perceived, or was
  ;; not where the last perception put it: a pick there needs a fresh perception (the planner
  ;; plans one; revalidate-suffix's PERCEIVE repair splices one in). Without this, every
  ;; replan picked again from the stale sighting, failed OBJECT_NOT_PERCEIVED at once and
  ;; replanned the same plan until max-goals ended the task. GRASP_FAILED: perception's
  ;; pose error (a fault profile's noise) was beyond the jaw's clearance; every strategy
  ;; grasped the same remembered pose again (bench-5 task 1 seed 1, perception-high: 8
  ;; GRASP_FAILED, FAILED 0 / 5); a new sighting draws a new estimate.
  (declare (salience ?*SALIENCE-MONITOR*))
  (plan-action (state EXECUTION-FAILED) (action-name pick|pick_stage|pick_insert)
               (failure-reason GRASP_LOST|OBJECT_NOT_PERCEIVED|GRASP_FAILED)
               (param-values $? ?l $?))
  ?p <- (wm-fact (predicate perceived) (args ?l))
  =>
  (retract ?p))

(defrule monitor-observation-done
  "Every monitor rule has seen the observation: retract it."
  (declare (salience ?*SALIENCE-MONITOR-DONE*))
  ?ob <- (observation)
  =>
  (retract ?ob))
