; As p01 but the tank holds 3 and every road is 4 long: no road can ever be driven, and the
; numeric relaxation sees it (fuel never exceeds 3), so this is proven unsolvable (exit 10).
(define (problem fuel-2)
  (:domain fuel-trucks)
  (:objects t1 - truck a b c - city)
  (:init (at t1 a)
         (road a b) (road b a) (road b c) (road c b)
         (station a)
         (= (fuel t1) 3) (= (capacity t1) 3)
         (= (distance a b) 4) (= (distance b a) 4)
         (= (distance b c) 4) (= (distance c b) 4)
         (= (fuel-used) 0))
  (:goal (at t1 c))
  (:metric minimize (fuel-used)))
