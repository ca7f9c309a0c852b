; RoboCup@Work transport with insertion: the 2016 model, written for this project.
; One robot, one gripper, platform slots; the robot drives only with a free gripper,
; so every carried object is staged on the rear platform. Costs: path-length for
; moves, 1 for every other action; metric minimise total-cost.
; align_base serves basic navigation (BNT): turn to a heading at a place and hold still
; for a pause; the knowledge base's navigation rules sequence it (rules/core/navigation.clp).
(define (domain atwork)
  (:requirements :strips :typing :negative-preconditions :action-costs)
  (:types location robot object gripper robot-platform heading pause)
  (:predicates
    (at ?r - robot ?l - location)
    (gripper-is-free ?g - gripper)
    (perceived ?l - location)
    (on ?o - object ?l - location)
    (holding ?g - gripper ?o - object)
    (stored ?o - object ?rp - robot-platform)
    (occupied ?rp - robot-platform)
    (container ?o - object)
    (in ?peg - object ?hole - object)
    (heavy ?o - object)
    (aligned ?r - robot ?l - location ?h - heading))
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

  (:action pick
    :parameters (?o - object ?l - location ?r - robot ?g - gripper)
    :precondition (and (on ?o ?l) (at ?r ?l) (perceived ?l) (gripper-is-free ?g)
                       (not (holding ?g ?o)) (not (heavy ?o)))
    :effect (and (holding ?g ?o) (not (on ?o ?l)) (not (gripper-is-free ?g))
                 (increase (total-cost) 1)))

  (:action place
    :parameters (?o - object ?l - location ?r - robot ?g - gripper)
    :precondition (and (at ?r ?l) (holding ?g ?o) (not (on ?o ?l)) (not (gripper-is-free ?g)))
    :effect (and (on ?o ?l) (not (holding ?g ?o)) (gripper-is-free ?g)
                 (increase (total-cost) 1)))

  (:action stage
    :parameters (?o - object ?rp - robot-platform ?g - gripper)
    :precondition (and (holding ?g ?o) (not (occupied ?rp)) (not (gripper-is-free ?g)))
    :effect (and (not (holding ?g ?o)) (gripper-is-free ?g) (stored ?o ?rp) (occupied ?rp)
                 (increase (total-cost) 1)))

  (:action unstage
    :parameters (?o - object ?rp - robot-platform ?g - gripper)
    :precondition (and (gripper-is-free ?g) (stored ?o ?rp) (not (holding ?g ?o)))
    :effect (and (not (gripper-is-free ?g)) (not (stored ?o ?rp)) (not (occupied ?rp))
                 (holding ?g ?o) (increase (total-cost) 1)))

  (:action insert
    :parameters (?peg - object ?hole - object ?g - gripper ?r - robot ?l - location)
    :precondition (and (at ?r ?l) (on ?hole ?l) (holding ?g ?peg) (container ?hole)
                       (not (gripper-is-free ?g)) (not (container ?peg)) (perceived ?l))
    :effect (and (not (holding ?g ?peg)) (gripper-is-free ?g) (in ?peg ?hole) (on ?peg ?l)
                 (heavy ?hole) (heavy ?peg) (increase (total-cost) 1)))

  (:action align_base
    :parameters (?l - location ?h - heading ?p - pause ?r - robot ?g - gripper)
    :precondition (and (at ?r ?l) (gripper-is-free ?g))
    :effect (and (aligned ?r ?l ?h) (increase (total-cost) 1)))
)
