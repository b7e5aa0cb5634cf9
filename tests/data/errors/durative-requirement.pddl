(define (domain durative-requirement)
  (:requirements :strips
                 :durative-actions)
  (:predicates (p)))
