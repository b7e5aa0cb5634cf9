; Switches with negative preconditions, written for the asymov tests.
(define (domain lights)
  (:requirements :strips :negative-preconditions)
  (:predicates (on ?l) (lamp ?l))
  (:action switch-on
    :parameters (?l)
    :precondition (and (lamp ?l) (not (on ?l)))
    :effect (on ?l))
  (:action switch-off
    :parameters (?l)
    :precondition (and (lamp ?l) (on ?l))
    :effect (not (on ?l))))
