; Trucks that burn fuel, written for the asymov tests: numeric preconditions, increase,
; decrease and assign, and a metric over a fluent.
(define (domain fuel-trucks)
  (:requirements :typing :numeric-fluents)
  (:types truck city)
  (:predicates (at ?t - truck ?c - city)
               (road ?a - city ?b - city)
               (station ?c - city))
  (:functions (fuel ?t - truck)
              (capacity ?t - truck)
              (distance ?a - city ?b - city)
              (fuel-used))

  (:action drive
    :parameters (?t - truck ?from - city ?to - city)
    :precondition (and (at ?t ?from) (road ?from ?to)
                       (>= (fuel ?t) (distance ?from ?to)))
    :effect (and (not (at ?t ?from)) (at ?t ?to)
                 (decrease (fuel ?t) (distance ?from ?to))
                 (increase (fuel-used) (distance ?from ?to))))

  (:action refuel
    :parameters (?t - truck ?c - city)
    :precondition (and (at ?t ?c) (station ?c))
    :effect (assign (fuel ?t) (capacity ?t))))
