; Locked doors, written for the asymov tests: disjunctive, existential and universal
; preconditions and imply.
(define (domain doors)
  (:requirements :typing :adl)
  (:types room key)
  (:constants exit - room)
  (:predicates (at ?r - room)
               (connected ?a - room ?b - room)
               (locked ?r - room)
               (opens ?k - key ?r - room)
               (key-at ?k - key ?r - room)
               (has ?k - key)
               (important ?k - key)
               (escaped))

  (:action move
    :parameters (?from - room ?to - room)
    :precondition (and (at ?from) (connected ?from ?to)
                       (or (not (locked ?to))
                           (exists (?k - key) (and (has ?k) (opens ?k ?to)))))
    :effect (and (at ?to) (not (at ?from))))

  (:action take
    :parameters (?k - key ?r - room)
    :precondition (and (at ?r) (key-at ?k ?r))
    :effect (and (has ?k) (not (key-at ?k ?r))))

  (:action escape
    :parameters ()
    :precondition (and (at exit)
                       (forall (?k - key) (imply (important ?k) (has ?k))))
    :effect (escaped)))
