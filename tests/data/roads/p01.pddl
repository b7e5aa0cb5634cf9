; s -> g directly costs 10; s -> m1 -> m2 -> g costs 1 + 1 + 1. Optimal cost 3 in 3 steps,
; while the shortest plan (1 step) costs 10.
(define (problem roads-1)
  (:domain roads)
  (:objects s m1 m2 g - place)
  (:init (at s)
         (road s g) (road s m1) (road m1 m2) (road m2 g)
         (= (road-length s g) 10) (= (road-length s m1) 1)
         (= (road-length m1 m2) 1) (= (road-length m2 g) 1)
         (= (total-cost) 0))
  (:goal (at g))
  (:metric minimize (total-cost)))
