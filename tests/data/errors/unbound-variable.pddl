(define (domain unbound-variable)
  (:requirements :strips)
  (:predicates (p ?x) (q ?x))
  (:action a
    :parameters (?x)
    :precondition (p ?x)
    :effect (q ?y)))
