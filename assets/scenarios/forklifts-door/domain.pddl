;; Problem 2 of the aSyMov paper (seed §6): the basic domain that `asymov gen-pddl` writes
;; (goto / pick / place over the special predicates), plus the purely symbolic part — a
;; magnetic key taken at key-position and a door opened at door-position (§6, "a
;; have-magnetic-key predicate, two specific positions, a get-the-key action and an open-door
;; action"). That the closed door blocks the passage is geometry only: links.yaml gives
;; (door-open) its geometric effect (the door body slides aside).
(define (domain asymov-door)
  (:requirements :strips :typing)
  (:types robot position road-type pos-type - object
          obj - robot)
  (:constants transit transfer grasp-placement - road-type
              init goal key-position door-position - pos-type)
  (:predicates (compose ?r1 - robot ?r2 - robot ?r3 - robot)
               (belongs-to ?p - position ?r - robot ?t - road-type)
               (is-specific-pos ?p - position ?t - pos-type)
               (path ?p1 - position ?p2 - position)
               (connection ?p1 - position ?p2 - position)
               (on ?r - robot ?p - position)
               (have-magnetic-key ?r - robot)
               (door-open))
  ;; a motion inside one roadmap
  (:action goto
    :parameters (?r - robot ?from - position ?to - position)
    :precondition (and (on ?r ?from) (path ?from ?to))
    :effect (and (not (on ?r ?from)) (on ?r ?to)))
  ;; composition: robot and object become the composed robot
  (:action pick
    :parameters (?r - robot ?o - obj ?c - robot ?pr - position ?po - position ?pc - position)
    :precondition (and (compose ?r ?o ?c) (on ?r ?pr) (on ?o ?po)
                       (belongs-to ?pr ?r transit) (belongs-to ?po ?o transit)
                       (belongs-to ?pc ?c grasp-placement)
                       (connection ?pr ?pc) (connection ?po ?pc))
    :effect (and (not (on ?r ?pr)) (not (on ?o ?po)) (on ?c ?pc)))
  ;; decomposition
  (:action place
    :parameters (?c - robot ?r - robot ?o - obj ?pc - position ?pr - position ?po - position)
    :precondition (and (compose ?r ?o ?c) (on ?c ?pc)
                       (belongs-to ?pc ?c grasp-placement)
                       (belongs-to ?pr ?r transit) (belongs-to ?po ?o transit)
                       (connection ?pc ?pr) (connection ?pc ?po))
    :effect (and (not (on ?c ?pc)) (on ?r ?pr) (on ?o ?po)))
  ;; purely symbolic actions, tied to specific positions (§3 is-specific-pos)
  (:action get-the-key
    :parameters (?r - robot ?p - position)
    :precondition (and (on ?r ?p) (is-specific-pos ?p key-position))
    :effect (have-magnetic-key ?r))
  (:action open-door
    :parameters (?r - robot ?p - position)
    :precondition (and (on ?r ?p) (is-specific-pos ?p door-position) (have-magnetic-key ?r))
    :effect (door-open)))
