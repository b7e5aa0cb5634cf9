(define (problem problem-unknown-type)
  (:domain tiny-gripper)
  (:objects ra rb - room
            b1 - ball
            left - hand)
  (:init (at-robby ra))
  (:goal (at-robby rb)))
