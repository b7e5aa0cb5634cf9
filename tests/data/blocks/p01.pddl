; Reverse a tower of three: a on b on c  ->  c on b on a. Optimal: 6 steps.
(define (problem reverse-3)
  (:domain untyped-blocks)
  (:objects a b c)
  (:init (block a) (block b) (block c)
         (on a b) (on b c) (ontable c) (clear a) (handempty))
  (:goal (and (on c b) (on b a))))
