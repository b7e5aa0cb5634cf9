(define (domain unknown-predicate)
  (:requirements :strips)
  (:predicates (p ?x) (q ?x))
  (:action a
    :parameters (?x)
    :precondition (p ?x)
    :effect (and (q ?x)
                 (r ?x))))
