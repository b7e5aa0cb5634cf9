# `asymov check` must report every mistake here, each at its line: 7, 13 and 17.
name: bad-several
static:
  - name: wall
    shapes:
      - box: [1, 1, 1]
        colour: [1, 0, 0]
robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    links:
      - name: chassis
        shapes: [{sphere: -0.5}]
objects:
  - name: crate
    shapes: [{box: [0.2, 0.2, 0.2]}]
    placements: [{support: shelf}]
