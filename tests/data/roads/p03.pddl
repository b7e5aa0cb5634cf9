; p02 with the factor written after (total-time): (* (total-time) 10). The same task, so the
; direct road is optimal again: 10 + 10 = 20.
(define (problem roads-3)
  (:domain roads)
  (:objects s m1 m2 g - place)
  (:init (at s)
         (road s g) (road s m1) (road m1 m2) (road m2 g)
         (= (road-length s g) 10) (= (road-length s m1) 1)
         (= (road-length m1 m2) 1) (= (road-length m2 g) 1)
         (= (total-cost) 0))
  (:goal (at g))
  (:metric minimize (+ (* (total-time) 10) (total-cost))))
