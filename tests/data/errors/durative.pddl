(define (domain durative)
  (:requirements :strips)
  (:predicates (p) (q))
  (:action a :parameters () :precondition (p) :effect (q))

  (:durative-action slow
    :parameters ()
    :duration (= ?duration 5)
    :condition (at start (p))
    :effect (at end (q))))
