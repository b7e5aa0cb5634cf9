; Turn a on and b off (a negative goal). Optimal: 2 steps.
(define (problem lights-1)
  (:domain lights)
  (:objects a b)
  (:init (lamp a) (lamp b) (on b))
  (:goal (and (on a) (not (on b)))))
