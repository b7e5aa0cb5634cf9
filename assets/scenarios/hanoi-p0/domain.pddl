;; Towers of Hanoi with physical discs (hanoi-p0, after the aSyMov thesis): the basic
;; goto / pick / place domain of `asymov gen-pddl` plus the symbolic rules of the game — a disc is
;; taken only when nothing is on it and put only on an empty peg or a larger disc that rests (a
;; disc on the forks is no place for another: pick takes its top from the clear places, place
;; gives it back). Where a disc rests is its position (on ?d ?p) with (pos-on ?p ?place);
;; links.yaml says which support each place is.
(define (domain asymov-hanoi)
  (:requirements :strips :typing)
  (:types robot position road-type pos-type place - object
          obj - robot)
  (:constants transit transfer grasp-placement - road-type
              init goal - pos-type)
  (:predicates (compose ?r1 - robot ?r2 - robot ?r3 - robot)
               (belongs-to ?p - position ?r - robot ?t - road-type)
               (is-specific-pos ?p - position ?t - pos-type)
               (path ?p1 - position ?p2 - position)
               (connection ?p1 - position ?p2 - position)
               (on ?r - robot ?p - position)
               (pos-on ?p - position ?pl - place)
               (top ?d - obj ?pl - place)
               (clear ?pl - place)
               (may-rest ?d - obj ?pl - place))
  (:action goto
    :parameters (?r - robot ?from - position ?to - position)
    :precondition (and (on ?r ?from) (path ?from ?to))
    :effect (and (not (on ?r ?from)) (on ?r ?to)))
  (:action pick
    :parameters (?r - robot ?o - obj ?c - robot ?pr - position ?po - position ?pc - position
                 ?below - place ?top - place)
    :precondition (and (compose ?r ?o ?c) (on ?r ?pr) (on ?o ?po)
                       (belongs-to ?pr ?r transit) (belongs-to ?po ?o transit)
                       (belongs-to ?pc ?c grasp-placement)
                       (connection ?pr ?pc) (connection ?po ?pc)
                       (pos-on ?po ?below) (top ?o ?top) (clear ?top))
    :effect (and (not (on ?r ?pr)) (not (on ?o ?po)) (on ?c ?pc) (clear ?below)
                 (not (clear ?top))))
  (:action place
    :parameters (?c - robot ?r - robot ?o - obj ?pc - position ?pr - position ?po - position
                 ?below - place ?top - place)
    :precondition (and (compose ?r ?o ?c) (on ?c ?pc)
                       (belongs-to ?pc ?c grasp-placement)
                       (belongs-to ?pr ?r transit) (belongs-to ?po ?o transit)
                       (connection ?pc ?pr) (connection ?pc ?po)
                       (pos-on ?po ?below) (clear ?below) (may-rest ?o ?below)
                       (top ?o ?top))
    :effect (and (not (on ?c ?pc)) (on ?r ?pr) (on ?o ?po) (not (clear ?below)) (clear ?top))))
