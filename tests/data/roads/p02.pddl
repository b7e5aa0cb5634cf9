; As p01, but every step also costs 10 through the metric: 10 * (total-time) + (total-cost).
; Now the direct road is optimal: 10 + 10 = 20, against 3 * 10 + 3 = 33 around.
(define (problem roads-2)
  (:domain roads)
  (:objects s m1 m2 g - place)
  (:init (at s)
         (road s g) (road s m1) (road m1 m2) (road m2 g)
         (= (road-length s g) 10) (= (road-length s m1) 1)
         (= (road-length m1 m2) 1) (= (road-length m2 g) 1)
         (= (total-cost) 0))
  (:goal (at g))
  (:metric minimize (+ (* 10 (total-time)) (total-cost))))
