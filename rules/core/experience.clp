;;; experience.clp -- count attempts and failures of every dispatched skill per action,
;;; place and object kind (experience facts). The counts start from an --experience file
;;; (asserted by agent/kb/executive.py) and are saved back at the end of the episode;
;;; strategies with the param cost-model expected turn them into planner costs
;;; (planning/problem.py: expected_costs).


;; its last location argument (a move's destination), else where the robot is believed to
;; be.
(deffunction experience-place
  "Where action ?name with arguments $?args happens."
  (?name $?args)
  (bind ?place nil)
  (foreach ?a ?args
    (if (any-factp ((?d domain-object)) (and (eq ?d:name ?a) (eq ?d:type location)))
      then (bind ?place ?a)))
  (if (eq ?place nil) then (bind ?place (robot-location)))
  (if (eq ?place nil) then - else ?place))

(deffunction experience-kind
  "The catalogue kind of the first object among $?args (- if there is none)."
  ($?args)
  (bind ?kind -)
  (foreach ?a ?args
    (if (eq ?kind -) then
      (do-for-fact ((?d domain-object)) (and (eq ?d:name ?a) (eq ?d:type object))
        (bind ?kind ?d:kind))))
  ?kind)

(deffunction experience-count
  "Add ?da attempts and ?df failures to the counts of (?action ?place ?kind)."
  (?action ?place ?kind ?da ?df)
  (if (not (do-for-fact ((?e experience))
                        (and (eq ?e:action ?action) (eq ?e:place ?place) (eq ?e:kind ?kind))
             (modify ?e (attempts (+ ?e:attempts ?da)) (failures (+ ?e:failures ?df)))))
    then (assert (experience (action ?action) (place ?place) (kind ?kind) (attempts ?da)
                             (failures ?df)))))

(deftemplate experience-counted
  "The skill request whose attempt was counted, where, and whether its failure was."
  (slot request (type INTEGER))
  (slot place (type SYMBOL))
  (slot kind (type SYMBOL))
  (slot failure-counted (type SYMBOL) (allowed-symbols FALSE TRUE) (default FALSE)))

(defrule experience-attempt
  "A skill was requested: one more attempt of its action at its place on its kind."
  (declare (salience ?*SALIENCE-EXPERIENCE*))
  (skill-request (id ?sid) (action-name ?n) (args $?args))
  (not (experience-counted (request ?sid)))
  =>
  (bind ?place (experience-place ?n ?args))
  (bind ?kind (experience-kind ?args))
  (experience-count ?n ?place ?kind 1 0)
  (assert (experience-counted (request ?sid) (place ?place) (kind ?kind))))

(defrule experience-failure
  "The skill failed: one more failure where its attempt was counted."
  (declare (salience ?*SALIENCE-EXPERIENCE*))
  (skill-result (id ?sid) (outcome FAILED))
  (skill-request (id ?sid) (action-name ?n))
  ?c <- (experience-counted (request ?sid) (place ?place) (kind ?kind) (failure-counted FALSE))
  =>
  (experience-count ?n ?place ?kind 0 1)
  (modify ?c (failure-counted TRUE)))

(defrule experience-forget
  "The skill request is gone (its result was taken): drop the bookkeeping of its attempt."
  ?c <- (experience-counted (request ?sid))
  (not (skill-request (id ?sid)))
  =>
  (retract ?c))
