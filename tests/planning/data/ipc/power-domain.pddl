; A small power-network domain in the style of IPC 2004 PSR (written for these tests):
; recursive derived predicates (fed), a derived predicate over a negation (isolated),
; a 0-ary derived predicate (unsafe) used negatively in a precondition, '=' and a constant.
(define (domain power)
  (:requirements :typing :derived-predicates :negative-preconditions :equality
                 :existential-preconditions :disjunctive-preconditions)
  (:types node)
  (:constants source - node)
  (:predicates (link ?a ?b - node) (closed ?a ?b - node) (fed ?n - node)
               (faulty ?n - node) (unsafe) (isolated ?n - node))
  (:derived (fed ?n - node)
    (or (= ?n source) (exists (?m - node) (and (fed ?m) (closed ?m ?n)))))
  (:derived (unsafe) (exists (?n - node) (and (fed ?n) (faulty ?n))))
  (:derived (isolated ?n - node) (not (fed ?n)))
  (:action close
    :parameters (?a ?b - node)
    :precondition (and (link ?a ?b) (not (closed ?a ?b)) (not (unsafe)))
    :effect (closed ?a ?b))
  (:action open
    :parameters (?a ?b - node)
    :precondition (closed ?a ?b)
    :effect (not (closed ?a ?b)))
  (:action repair
    :parameters (?n - node)
    :precondition (and (faulty ?n) (isolated ?n))
    :effect (not (faulty ?n))))
