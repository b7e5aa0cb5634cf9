(define (domain duplicate-parameter)
  (:requirements :strips)
  (:predicates (link ?a ?b))
  (:action connect
    :parameters (?a ?b ?a)
    :precondition ()
    :effect (link ?a ?b)))
