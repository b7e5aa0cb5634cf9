(define (domain trailing)
  (:requirements :strips)
  (:predicates (p)))
(:action stray :parameters () :effect (p))
