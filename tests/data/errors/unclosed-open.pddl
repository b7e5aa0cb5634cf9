(define (domain unclosed)
  (:requirements :strips)
  (:predicates (p))
  (:action a
    :parameters ()
    :precondition (p)
    :effect (not (p)))
