; Forklifts moving boxes between rooms: the symbolic skeleton of the paper's forklift worlds
; (seed section 6), without geometry. Bundled as the main job's example until the hybrid
; planner exists.
(define (domain forklifts)
  (:requirements :strips :typing :negative-preconditions :conditional-effects)
  (:types forklift box - movable
          room)
  (:predicates (at ?m - movable ?r - room)
               (connected ?a ?b - room)
               (door-between ?a ?b - room)
               (door-open ?a ?b - room)
               (carrying ?f - forklift ?b - box)
               (free ?f - forklift))

  (:action open-door
    :parameters (?f - forklift ?a ?b - room)
    :precondition (and (at ?f ?a) (door-between ?a ?b) (not (door-open ?a ?b)))
    :effect (and (door-open ?a ?b) (door-open ?b ?a)))

  ; moving a loaded forklift moves its box too
  (:action goto
    :parameters (?f - forklift ?a ?b - room)
    :precondition (and (at ?f ?a) (connected ?a ?b)
                       (or (not (door-between ?a ?b)) (door-open ?a ?b)))
    :effect (and (not (at ?f ?a)) (at ?f ?b)
                 (forall (?x - box)
                   (when (carrying ?f ?x) (and (not (at ?x ?a)) (at ?x ?b))))))

  (:action pick
    :parameters (?f - forklift ?x - box ?r - room)
    :precondition (and (at ?f ?r) (at ?x ?r) (free ?f))
    :effect (and (carrying ?f ?x) (not (free ?f))))

  (:action place
    :parameters (?f - forklift ?x - box ?r - room)
    :precondition (and (at ?f ?r) (carrying ?f ?x))
    :effect (and (not (carrying ?f ?x)) (free ?f))))
