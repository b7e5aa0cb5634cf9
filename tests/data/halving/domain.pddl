; Shrinking a fluent by scaling, written for the asymov tests: scale-down by 2 and scale-up by
; 0.5 move a value toward 0.
(define (domain halving)
  (:requirements :numeric-fluents)
  (:functions (money))
  (:action halve
    :parameters ()
    :precondition (> (money) 0)
    :effect (scale-down (money) 2))
  (:action shrink
    :parameters ()
    :precondition (> (money) 100)
    :effect (scale-up (money) 0.5)))
