(define (problem problem-object-retyped)
  (:domain tiny-gripper)
  (:objects ra rb - room b1 - ball
            ra - gripper)
  (:init (at-robby ra))
  (:goal (at-robby rb)))
