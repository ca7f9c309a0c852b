; Every feature of the user-PDDL fragment at once (written for the tests): typing, a
; constant, '=', negative preconditions, a disjunction, an implication, an existential
; precondition, universally quantified conditional effects, a recursive derived predicate,
; action costs as constants and as function terms; the problem starts at total-cost 10.
(define (domain combo)
  (:requirements :adl :derived-predicates :action-costs)
  (:types place pkg truck)
  (:constants depot - place)
  (:predicates (at ?t - truck ?p - place) (in ?k - pkg ?t - truck) (on ?k - pkg ?p - place)
               (road ?a ?b - place) (open ?p - place) (reachable ?p - place)
               (delivered ?k - pkg) (wanted ?k - pkg ?p - place))
  (:functions (dist ?a ?b - place) (total-cost))
  (:derived (reachable ?p - place)
    (or (= ?p depot) (exists (?q - place) (and (reachable ?q) (road ?q ?p) (open ?p)))))
  (:action drive
    :parameters (?t - truck ?a ?b - place)
    :precondition (and (at ?t ?a) (road ?a ?b) (not (= ?a ?b)) (reachable ?b))
    :effect (and (not (at ?t ?a)) (at ?t ?b) (increase (total-cost) (dist ?a ?b))))
  (:action load
    :parameters (?k - pkg ?t - truck ?p - place)
    :precondition (and (at ?t ?p) (on ?k ?p) (not (delivered ?k)))
    :effect (and (not (on ?k ?p)) (in ?k ?t) (increase (total-cost) 1)))
  (:action unload-all
    :parameters (?t - truck ?p - place)
    :precondition (and (at ?t ?p) (exists (?k - pkg) (in ?k ?t)))
    :effect (and (forall (?k - pkg) (when (in ?k ?t) (and (not (in ?k ?t)) (on ?k ?p))))
                 (forall (?k - pkg) (when (and (in ?k ?t) (wanted ?k ?p)) (delivered ?k)))
                 (increase (total-cost) 2)))
  (:action open-gate
    :parameters (?p - place)
    :precondition (and (not (open ?p)) (imply (= ?p depot) (open ?p)))
    :effect (and (open ?p) (increase (total-cost) 5))))
