; Only the amphibian can take the crate from town (road) over to the island (river).
; Optimal: 4 steps (load, drive town port, sail port island, unload).
(define (problem amphibian-1)
  (:domain amphibian)
  (:objects duck - amphibian
            jeep - car
            ferry - boat
            town port island - place
            crate - cargo)
  (:init (at duck town) (at jeep port) (at ferry island) (at crate town)
         (road town port) (road port town)
         (river port island) (river island port))
  (:goal (at crate island)))
