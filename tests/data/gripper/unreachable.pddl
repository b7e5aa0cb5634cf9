; The attic is connected to nothing: the goal is unreachable even ignoring deletes (exit 10).
(define (problem tiny-gripper-attic)
  (:domain tiny-gripper)
  (:objects ra rb attic - room
            b1 - ball
            left - gripper)
  (:init (at-robby ra) (at b1 ra) (free left)
         (connected ra rb) (connected rb ra))
  (:goal (at b1 attic)))
