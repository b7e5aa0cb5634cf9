; Two balls from room ra to room rb. Optimal: 5 steps (pick, pick, move, drop, drop).
(define (problem tiny-gripper-2)
  (:domain tiny-gripper)
  (:objects ra rb - room
            b1 b2 - ball
            left right - gripper)
  (:init (at-robby ra)
         (at b1 ra) (at b2 ra)
         (free left) (free right)
         (connected ra rb) (connected rb ra))
  (:goal (and (at b1 rb) (at b2 rb))))
