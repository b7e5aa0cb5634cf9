; Vehicles on roads and rivers, written for the asymov tests: `either` in a type declaration
; (an amphibian is both a car and a boat) and in parameter and predicate types.
(define (domain amphibian)
  (:requirements :typing)
  (:types car boat - vehicle
          amphibian - (either car boat)
          place cargo)
  (:predicates (at ?x - (either vehicle cargo) ?p - place)
               (in ?c - cargo ?v - vehicle)
               (road ?a ?b - place)
               (river ?a ?b - place))
  (:action drive
    :parameters (?v - car ?a ?b - place)
    :precondition (and (at ?v ?a) (road ?a ?b))
    :effect (and (at ?v ?b) (not (at ?v ?a))))
  (:action sail
    :parameters (?v - boat ?a ?b - place)
    :precondition (and (at ?v ?a) (river ?a ?b))
    :effect (and (at ?v ?b) (not (at ?v ?a))))
  (:action load
    :parameters (?c - cargo ?v - (either car boat) ?p - place)
    :precondition (and (at ?c ?p) (at ?v ?p))
    :effect (and (in ?c ?v) (not (at ?c ?p))))
  (:action unload
    :parameters (?c - cargo ?v - vehicle ?p - place)
    :precondition (and (in ?c ?v) (at ?v ?p))
    :effect (and (at ?c ?p) (not (in ?c ?v)))))
