; A disjunctive goal with a quantifier: be in the vault, or have escaped holding every key.
; Optimal: 2 steps (take red, move to the vault).
(define (problem doors-2)
  (:domain doors)
  (:objects hall vault - room
            red gold - key)
  (:init (at hall)
         (connected hall vault) (connected vault hall)
         (connected hall exit) (connected exit hall)
         (locked vault) (opens red vault)
         (key-at red hall) (key-at gold vault))
  (:goal (or (at vault)
             (and (escaped) (forall (?k - key) (has ?k))))))
