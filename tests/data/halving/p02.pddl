; From 400 to at most 150 with scale-up by 0.5: shrink (400 -> 200), shrink (200 -> 100).
; Optimal: 2 steps (halve does the same).
(define (problem halving-2)
  (:domain halving)
  (:init (= (money) 400))
  (:goal (and (<= (money) 150) (> (money) 90))))
