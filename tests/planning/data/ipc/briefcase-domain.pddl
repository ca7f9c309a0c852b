; Briefcase world with a lock (written for these tests): universal conditional effects,
; forall/imply/exists/or in preconditions and goals, a constant, '='.
(define (domain briefcase)
  (:requirements :adl)
  (:types place thing)
  (:constants case - thing)
  (:predicates (at ?t - thing ?p - place) (in ?t - thing) (locked))
  (:action move
    :parameters (?from ?to - place)
    :precondition (and (at case ?from) (not (= ?from ?to)) (not (locked)))
    :effect (and (at case ?to) (not (at case ?from))
                 (forall (?t - thing)
                   (when (and (in ?t) (not (= ?t case)))
                         (and (at ?t ?to) (not (at ?t ?from)))))))
  (:action put-in
    :parameters (?t - thing ?p - place)
    :precondition (and (not (= ?t case)) (at ?t ?p) (at case ?p) (not (in ?t)))
    :effect (in ?t))
  (:action take-out
    :parameters (?t - thing)
    :precondition (in ?t)
    :effect (not (in ?t)))
  (:action toggle-lock
    :parameters ()
    :precondition (or (locked)
                      (forall (?t - thing) (imply (in ?t) (exists (?p - place) (at ?t ?p)))))
    :effect (and (when (locked) (not (locked))) (when (not (locked)) (locked)))))
