; 10 switches: 1024 settings, exhausted in well under a second.
(define (problem trap-10)
  (:domain trap)
  (:objects s1 s2 s3 s4 s5 s6 s7 s8 s9 s10)
  (:init (ready) (switch s1) (switch s2) (switch s3) (switch s4) (switch s5) (switch s6) (switch s7) (switch s8) (switch s9) (switch s10))
  (:goal (and (done) (on s1))))
