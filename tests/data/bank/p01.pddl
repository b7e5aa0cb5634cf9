; From 1 to at least 10. Optimal: 4 steps (e.g. double x 4, or deposit, deposit, buy-ticket,
; jackpot); 3 steps reach at most 8.
(define (problem bank-1)
  (:domain bank)
  (:init (= (money) 1))
  (:goal (>= (money) 10)))
