(define (domain unknown-type)
  (:requirements :strips :typing)
  (:types room ball)
  (:predicates (at ?b - ball ?r - room))
  (:action kick
    :parameters (?b - ball ?from - room ?to - hallway)
    :precondition (at ?b ?from)
    :effect (and (at ?b ?to) (not (at ?b ?from)))))
