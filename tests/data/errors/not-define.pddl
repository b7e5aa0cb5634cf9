(domain oops
  (:predicates (p)))
