(define (domain wrong-arity)
  (:requirements :strips :typing)
  (:types room)
  (:predicates (at ?r - room) (connected ?a ?b - room))
  (:action move
    :parameters (?from ?to - room)
    :precondition (and (at ?from) (connected ?from))
    :effect (and (at ?to) (not (at ?from)))))
