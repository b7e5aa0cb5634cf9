; bump x three times, then copy it into y. Optimal: 4 steps.
(define (problem copy-1)
  (:domain copy)
  (:init (= (x) 0) (= (y) 0))
  (:goal (>= (y) 3)))
