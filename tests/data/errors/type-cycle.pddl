(define (domain type-cycle)
  (:requirements :typing)
  (:types a - b
          b - a)
  (:predicates (p ?x - a)))
