; A domain cut off in the middle of an action: the innermost open list is the effect's (and.
(define (domain truncated)
  (:requirements :strips)
  (:predicates (p) (q))
  (:action a
    :parameters ()
    :precondition (p)
    :effect (and (q)
