; The paycheck is in the briefcase at home and must stay home; the dictionary must go to the
; office. Optimal: 3 steps (take-out paycheck, put-in dictionary home, move home office).
(define (problem briefcase-1)
  (:domain briefcase)
  (:objects home office - location
            dictionary paycheck - portable)
  (:init (at-bc home) (at dictionary home) (at paycheck home) (in paycheck))
  (:goal (and (at dictionary office) (at paycheck home))))
