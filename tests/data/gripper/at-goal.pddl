; The goal already holds in the initial state: the empty plan.
(define (problem tiny-gripper-done)
  (:domain tiny-gripper)
  (:objects ra rb - room b1 - ball left - gripper)
  (:init (at-robby ra) (at b1 rb) (free left) (connected ra rb) (connected rb ra))
  (:goal (at b1 rb)))
