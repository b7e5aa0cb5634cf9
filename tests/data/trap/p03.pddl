; 3 switches: 8 settings, then the search space is exhausted.
(define (problem trap-3)
  (:domain trap)
  (:objects s1 s2 s3)
  (:init (ready) (switch s1) (switch s2) (switch s3))
  (:goal (and (done) (on s1))))
