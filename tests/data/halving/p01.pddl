; From 16 to at most 5: halve, halve (16 -> 8 -> 4). Optimal: 2 steps.
(define (problem halving-1)
  (:domain halving)
  (:init (= (money) 16))
  (:goal (<= (money) 5)))
