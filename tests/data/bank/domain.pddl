; A numeric toy, written for the asymov tests: assign, increase, decrease, scale-up and
; scale-down, and a numeric goal.
(define (domain bank)
  (:requirements :numeric-fluents)
  (:predicates (has-ticket))
  (:functions (money))
  (:action deposit
    :parameters ()
    :precondition ()
    :effect (increase (money) 1))
  (:action double
    :parameters ()
    :precondition (> (money) 0)
    :effect (scale-up (money) 2))
  (:action halve
    :parameters ()
    :precondition (> (money) 0)
    :effect (scale-down (money) 2))
  (:action buy-ticket
    :parameters ()
    :precondition (and (>= (money) 3) (not (has-ticket)))
    :effect (and (has-ticket) (decrease (money) 3)))
  (:action jackpot
    :parameters ()
    :precondition (has-ticket)
    :effect (and (not (has-ticket)) (assign (money) 20))))
