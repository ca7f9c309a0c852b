; A ferry with action costs (written for these tests): costs as constants and as a
; function term, a constant, negative preconditions, '='; problems may start with a
; non-zero total-cost.
(define (domain ferry)
  (:requirements :typing :action-costs :negative-preconditions :equality)
  (:types port car)
  (:constants home - port)
  (:predicates (at-ferry ?p - port) (at ?c - car ?p - port) (on ?c - car) (empty))
  (:functions (sail-cost ?a ?b - port) - number (total-cost) - number)
  (:action sail
    :parameters (?a ?b - port)
    :precondition (and (at-ferry ?a) (not (= ?a ?b)))
    :effect (and (at-ferry ?b) (not (at-ferry ?a)) (increase (total-cost) (sail-cost ?a ?b))))
  (:action board
    :parameters (?c - car ?p - port)
    :precondition (and (at ?c ?p) (at-ferry ?p) (empty))
    :effect (and (on ?c) (not (at ?c ?p)) (not (empty)) (increase (total-cost) 1)))
  (:action debark
    :parameters (?c - car ?p - port)
    :precondition (and (on ?c) (at-ferry ?p) (not (empty)))
    :effect (and (at ?c ?p) (not (on ?c)) (empty) (increase (total-cost) 2))))
