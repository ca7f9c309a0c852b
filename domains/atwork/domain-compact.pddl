; The atwork transport domain after a domain analysis (same executable actions as domain.pddl).
; Findings on domain.pddl and what this variant does about them:
; 1. The three platform slots are interchangeable: every stage chooses among the free slots,
;    so a plan with k staged objects has up to 3^k symmetric twins the search explores.
;    Here the platform is a counter (free-slots n0..n3, succ); the executor picks the concrete
;    slot at dispatch (planning.compact.expand_compact_plan: first free slot in slot order).
; 2. The robot may only drive with a free gripper, so between two free-gripper states a plan
;    does exactly pick->{stage,place,insert} or unstage->{stage,place,insert}; pick->place at
;    the same table and unstage->stage change nothing. The useful pairs are macro actions here
;    (pick_stage, pick_insert, unstage_place, unstage_insert, cost 2 = the sum) that expand to
;    the two primitive actions; the gripper state vanishes from the search (depth halves).
; 3. `perceived` bookkeeping: kept, and perceive_location stays an action, because the
;    executor runs it; it costs one action per visit where something is picked or inserted.
; 4. Trivial preconditions dropped: (not (holding ?g ?o)) for pick/unstage, (not (on ?o ?l))
;    for place of a held object.
; The primitive place/stage/insert from the hand remain for a world where the gripper
; already holds an object. Costs are identical, so optimal costs of both variants agree.
(define (domain atwork)
  (:requirements :strips :typing :negative-preconditions :action-costs)
  (:types location robot object gripper count)
  (:predicates
    (at ?r - robot ?l - location)
    (gripper-is-free ?g - gripper)
    (perceived ?l - location)
    (on ?o - object ?l - location)
    (holding ?g - gripper ?o - object)
    (stored ?o - object)
    (free-slots ?n - count)
    (succ ?n ?m - count)
    (container ?o - object)
    (in ?peg - object ?hole - object)
    (heavy ?o - object))
  (:functions
    (path-length ?from - location ?to - location)
    (total-cost))

  (:action move_base_safe
    :parameters (?from - location ?to - location ?r - robot ?g - gripper)
    :precondition (and (at ?r ?from) (gripper-is-free ?g))
    :effect (and (not (at ?r ?from)) (at ?r ?to)
                 (not (perceived ?from)) (not (perceived ?to))
                 (increase (total-cost) (path-length ?from ?to))))

  (:action perceive_location
    :parameters (?l - location ?r - robot ?g - gripper)
    :precondition (and (at ?r ?l) (gripper-is-free ?g) (not (perceived ?l)))
    :effect (and (perceived ?l) (increase (total-cost) 1)))

  (:action pick_stage
    :parameters (?o - object ?l - location ?r - robot ?g - gripper ?n ?m - count)
    :precondition (and (on ?o ?l) (at ?r ?l) (perceived ?l) (gripper-is-free ?g)
                       (not (heavy ?o)) (free-slots ?n) (succ ?m ?n))
    :effect (and (not (on ?o ?l)) (stored ?o) (not (free-slots ?n)) (free-slots ?m)
                 (increase (total-cost) 2)))

  (:action pick_insert
    :parameters (?peg - object ?hole - object ?l - location ?r - robot ?g - gripper)
    :precondition (and (on ?peg ?l) (at ?r ?l) (perceived ?l) (gripper-is-free ?g)
                       (not (heavy ?peg)) (on ?hole ?l) (container ?hole) (not (container ?peg)))
    :effect (and (in ?peg ?hole) (heavy ?hole) (heavy ?peg) (increase (total-cost) 2)))

  (:action unstage_place
    :parameters (?o - object ?l - location ?r - robot ?g - gripper ?n ?m - count)
    :precondition (and (at ?r ?l) (gripper-is-free ?g) (stored ?o) (free-slots ?n) (succ ?n ?m))
    :effect (and (not (stored ?o)) (on ?o ?l) (not (free-slots ?n)) (free-slots ?m)
                 (increase (total-cost) 2)))

  (:action unstage_insert
    :parameters (?peg - object ?hole - object ?l - location ?r - robot ?g - gripper ?n ?m - count)
    :precondition (and (at ?r ?l) (gripper-is-free ?g) (stored ?peg) (free-slots ?n) (succ ?n ?m)
                       (on ?hole ?l) (container ?hole) (not (container ?peg)) (perceived ?l))
    :effect (and (not (stored ?peg)) (on ?peg ?l) (in ?peg ?hole) (heavy ?hole) (heavy ?peg)
                 (not (free-slots ?n)) (free-slots ?m) (increase (total-cost) 2)))

  (:action place
    :parameters (?o - object ?l - location ?r - robot ?g - gripper)
    :precondition (and (at ?r ?l) (holding ?g ?o))
    :effect (and (on ?o ?l) (not (holding ?g ?o)) (gripper-is-free ?g)
                 (increase (total-cost) 1)))

  (:action stage
    :parameters (?o - object ?g - gripper ?n ?m - count)
    :precondition (and (holding ?g ?o) (free-slots ?n) (succ ?m ?n))
    :effect (and (not (holding ?g ?o)) (gripper-is-free ?g) (stored ?o)
                 (not (free-slots ?n)) (free-slots ?m) (increase (total-cost) 1)))

  (:action insert
    :parameters (?peg - object ?hole - object ?g - gripper ?r - robot ?l - location)
    :precondition (and (at ?r ?l) (on ?hole ?l) (holding ?g ?peg) (container ?hole)
                       (not (container ?peg)) (perceived ?l))
    :effect (and (not (holding ?g ?peg)) (gripper-is-free ?g) (in ?peg ?hole) (on ?peg ?l)
                 (heavy ?hole) (heavy ?peg) (increase (total-cost) 1)))
)
