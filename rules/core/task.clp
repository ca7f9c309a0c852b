;;; task.clp -- task goals: achieved, unachievable, and the task's final state.

(deffunction task-final-state
  "COMPLETED, PARTIAL or FAILED, from the task goals and waypoints."
  ()
  (if (and (not (any-factp ((?t task-goal)) (neq ?t:state ACHIEVED)))
           (not (any-factp ((?w task-waypoint)) (neq ?w:state VISITED))))
    then COMPLETED
    else (if (or (any-factp ((?t task-goal)) (eq ?t:state ACHIEVED))
                 (any-factp ((?w task-waypoint)) (eq ?w:state VISITED)))
           then PARTIAL else FAILED)))

(deffunction last-goal-message
  "The message of the most recent goal (an empty string if there is none)."
  ()
  (bind ?best 0)
  (bind ?msg "")
  (do-for-all-facts ((?g goal)) (> ?g:id ?best) (bind ?best ?g:id) (bind ?msg ?g:message))
  ?msg)

(defrule task-goal-achieved
  "An object of the goal's kind is believed on the goal's place: ACHIEVED."
  (declare (salience ?*SALIENCE-TASK-PROGRESS*))
  ?t <- (task-goal (id ?id) (state OPEN) (object-type ?k) (place ?l) (into nil) (obj ?pin)
                   (assigned ?a))
  (domain-object (name ?o&:(or (eq ?pin nil) (eq ?pin ?o))) (kind ?k))
  (wm-fact (predicate on) (args ?o ?l))
  (not (task-goal (achieved-by ?o)))
  ;; Of several such goals, the one assigned to ?o, else an unassigned one: a goal assigned
  ;; to another instance (on its way there, on the platform) stays that instance's.
  (not (task-goal (id ~?id) (state OPEN) (object-type ?k) (place ?l) (into nil)
                  (assigned ?o&~?a)))
  (not (task-goal (id ~?id) (state OPEN) (object-type ?k) (place ?l) (into nil)
                  (obj ?p2&:(or (eq ?p2 nil) (eq ?p2 ?o)))
                  (assigned nil&:(and (neq ?a nil) (neq ?a ?o)))))
  =>
  (modify ?t (state ACHIEVED) (achieved-by ?o)))

(defrule task-goal-achieved-into
  "An object of the goal's kind is believed in a fitting container on the place: ACHIEVED."
  (declare (salience ?*SALIENCE-TASK-PROGRESS*))
  ?t <- (task-goal (id ?id) (state OPEN) (object-type ?k) (place ?l) (into ?c&~nil) (obj ?pin)
                   (assigned ?a))
  (domain-object (name ?o&:(or (eq ?pin nil) (eq ?pin ?o))) (kind ?k))
  (wm-fact (predicate on) (args ?o ?l))
  (wm-fact (predicate in) (args ?o ?h))
  (domain-object (name ?h) (kind ?hk&:(or (eq ?h ?c) (eq ?hk ?c))))
  (not (task-goal (achieved-by ?o)))
  ;; the goal assigned to ?o first, then an unassigned one (see task-goal-achieved)
  (not (task-goal (id ~?id) (state OPEN) (object-type ?k) (place ?l) (into ?c)
                  (assigned ?o&~?a)))
  (not (task-goal (id ~?id) (state OPEN) (object-type ?k) (place ?l) (into ?c)
                  (obj ?p2&:(or (eq ?p2 nil) (eq ?p2 ?o)))
                  (assigned nil&:(and (neq ?a nil) (neq ?a ?o)))))
  =>
  (modify ?t (state ACHIEVED) (achieved-by ?o)))

(defrule task-goal-undone
  "The object that achieved a task goal is believed elsewhere now: the goal is OPEN again."
  ;; The agent took it away (the planner was free to use it for another goal of its type:
  ;; an R20 the task put on S7 carried to S5 while an R20 to S7 was wanted), or saw it
  ;; elsewhere. Not when it is only unseen (LOST): that is the search's business.
  (declare (salience ?*SALIENCE-TASK-PROGRESS*))
  ?t <- (task-goal (state ACHIEVED) (place ?l) (achieved-by ?o&~nil))
  (not (wm-fact (predicate on) (args ?o ?l)))
  (or (wm-fact (predicate on) (args ?o ?))
      (wm-fact (predicate stored) (args ?o ?))
      (wm-fact (predicate holding) (args ? ?o)))
  =>
  (modify ?t (state OPEN) (achieved-by nil) (assigned nil)))

(defrule task-goal-unassign-unusable
  "A task goal assigned to a LOST or GIVEN-UP object is free for another instance."
  (declare (salience ?*SALIENCE-TASK-GOAL-RELEASE*))
  ?t <- (task-goal (state OPEN) (assigned ?o&~nil))
  (object-status (name ?o))
  =>
  (modify ?t (assigned nil)))

(defrule task-goal-unachievable
  "No usable instance of the kind is left for this task goal."
  (declare (salience ?*SALIENCE-TASK-GOAL-STATUS*))
  ?t <- (task-goal (id ?id) (state OPEN) (object-type ?k) (obj ?pin) (assigned nil))
  (not (and (domain-object (name ?o&:(or (eq ?pin nil) (eq ?pin ?o))) (kind ?k))
            (not (object-status (name ?o)))
            (not (task-goal (id ~?id) (achieved-by ?o)))
            (not (task-goal (id ~?id) (state OPEN) (assigned ?o)))))
  =>
  (bind ?why "")
  (do-for-all-facts ((?o domain-object) (?s object-status))
                    (and (eq ?o:kind ?k) (eq ?s:name ?o:name))
    (bind ?why (str-cat ?why (if (eq ?why "") then "" else ", ") ?o:name " "
                        (lowcase ?s:status))))
  (modify ?t (state UNACHIEVABLE)
          (reason (str-cat "no usable " ?k " left"
                           (if (neq ?why "") then (str-cat " (" ?why ")") else "")))))

(defrule task-goal-achievable-again
  "An instance of the kind is usable again (e.g. a LOST object was seen): reopen the goal."
  (declare (salience ?*SALIENCE-TASK-GOAL-STATUS*))
  ?t <- (task-goal (id ?id) (state UNACHIEVABLE) (object-type ?k) (obj ?pin))
  (domain-object (name ?o&:(or (eq ?pin nil) (eq ?pin ?o))) (kind ?k))
  (not (object-status (name ?o)))
  (not (task-goal (id ~?id) (achieved-by ?o)))
  (not (task-goal (id ~?id) (state OPEN) (assigned ?o)))
  =>
  (modify ?t (state OPEN) (reason "")))

(defrule task-finished
  "No goal is active and no task goal is open."
  (declare (salience ?*SALIENCE-TASK-END*))
  ?t <- (task (state RUNNING))
  (not (goal (mode ~RETRACTED)))
  (not (task-goal (state OPEN)))
  (not (task-waypoint (state OPEN)))
  =>
  (modify ?t (state (task-final-state))))

(defrule task-stuck
  "No goal is active, task goals are still open, and nothing formulates a new goal."
  (declare (salience ?*SALIENCE-TASK-END*))
  ?t <- (task (state RUNNING))
  (goal)
  (not (goal (mode ~RETRACTED)))
  (or (task-goal (state OPEN)) (task-waypoint (state OPEN)))
  =>
  (modify ?t (state (task-final-state))
          (message (str-cat "no goal left to pursue while task goals are open; last goal: "
                            (last-goal-message)))))
