; Three balls, three rooms in a line (ra - rb - rc); balls end in rc, one comes back to ra.
(define (problem tiny-gripper-3)
  (:domain tiny-gripper)
  (:objects ra rb rc - room
            b1 b2 b3 - ball
            left right - gripper)
  (:init (at-robby ra)
         (at b1 ra) (at b2 ra) (at b3 rc)
         (free left) (free right)
         (connected ra rb) (connected rb ra) (connected rb rc) (connected rc rb))
  (:goal (and (at b1 rc) (at b2 rc) (at b3 ra))))
