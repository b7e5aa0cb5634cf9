; A trap, written for the asymov tests: switches may be flipped only while (ready) holds, and
; (finish) needs every switch off and ends (ready). The goal (and (done) (on s1)) is reachable
; when deletes are ignored but not in fact, so a complete search must visit all 2^n switch
; settings before it can say so (exit 11).
(define (domain trap)
  (:requirements :strips :negative-preconditions)
  (:predicates (switch ?s) (on ?s) (ready) (done))
  (:action flip-on
    :parameters (?s)
    :precondition (and (ready) (switch ?s) (not (on ?s)))
    :effect (on ?s))
  (:action flip-off
    :parameters (?s)
    :precondition (and (ready) (switch ?s) (on ?s))
    :effect (not (on ?s)))
  (:action finish
    :parameters ()
    :precondition (and (ready) (forall (?s) (imply (switch ?s) (not (on ?s)))))
    :effect (and (done) (not (ready)))))
