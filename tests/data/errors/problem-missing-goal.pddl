(define (problem problem-missing-goal)
  (:domain tiny-gripper)
  (:objects ra - room)
  (:init (at-robby ra)))
