# A well-formed world whose robot starts inside a wall: `asymov check` exits 30.
name: bad-initial-collision
static:
  - name: wall
    pose: {xyz: [1, 0, 0.5]}
    shapes: [{box: [0.2, 4, 1]}]
robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    initial: [0.8, 0, 0]
    links:
      - name: chassis
        shapes: [{box: [0.8, 0.5, 0.3], pose: {xyz: [0, 0, 0.15]}}]
