; Two forklifts, two boxes, three rooms in a row; the door between the middle room and the
; store is closed at the start.
(define (problem forklifts-two-rooms)
  (:domain forklifts)
  (:objects forklift-1 forklift-2 - forklift
            big-box small-box - box
            room-a corridor store - room)
  (:init (at forklift-1 room-a) (at forklift-2 store)
         (at big-box room-a) (at small-box corridor)
         (free forklift-1) (free forklift-2)
         (connected room-a corridor) (connected corridor room-a)
         (connected corridor store) (connected store corridor)
         (door-between corridor store) (door-between store corridor))
  (:goal (and (at big-box store) (at small-box room-a)
              (at forklift-1 room-a))))
