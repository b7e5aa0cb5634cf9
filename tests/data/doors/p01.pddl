; The gold key is important and lies in the locked vault, which the red key opens; the blue
; key is not important. Optimal: 6 steps (take red, move to vault, take gold, back to hall,
; move to exit, escape).
(define (problem doors-1)
  (:domain doors)
  (:objects hall vault - room
            red gold blue - key)
  (:init (at hall)
         (connected hall vault) (connected vault hall)
         (connected hall exit) (connected exit hall)
         (locked vault)
         (opens red vault)
         (key-at red hall) (key-at blue hall) (key-at gold vault)
         (important gold))
  (:goal (escaped)))
