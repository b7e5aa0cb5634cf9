; Roads with lengths as action costs (:action-costs, total-cost), written for the asymov tests.
(define (domain roads)
  (:requirements :typing :action-costs)
  (:types place)
  (:predicates (at ?p - place) (road ?a - place ?b - place) (visited ?p - place))
  (:functions (road-length ?a - place ?b - place) (total-cost) - number)
  (:action drive
    :parameters (?a - place ?b - place)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (at ?b) (not (at ?a)) (visited ?b)
                 (increase (total-cost) (road-length ?a ?b))))
  (:action wait
    :parameters (?p - place)
    :precondition (at ?p)
    :effect (increase (total-cost) 2)))
