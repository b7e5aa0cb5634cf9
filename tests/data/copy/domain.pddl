; An assign whose value is another fluent, written for the asymov tests. The order of the
; actions matters to the relaxation bug this exposes (copy is declared before bump).
(define (domain copy)
  (:requirements :numeric-fluents)
  (:functions (x) (y))
  (:action copy
    :parameters ()
    :precondition ()
    :effect (assign (y) (x)))
  (:action bump
    :parameters ()
    :precondition ()
    :effect (increase (x) 1)))
