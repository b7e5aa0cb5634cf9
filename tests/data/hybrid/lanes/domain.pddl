; Robots move between positions; the validator replays a hybrid plan's actions on it.
(define (domain lanes)
  (:requirements :strips :typing)
  (:types robot position)
  (:predicates (at ?r - robot ?p - position) (path ?p1 ?p2 - position))
  (:action goto
    :parameters (?r - robot ?from ?to - position)
    :precondition (and (at ?r ?from) (path ?from ?to))
    :effect (and (at ?r ?to) (not (at ?r ?from)))))
