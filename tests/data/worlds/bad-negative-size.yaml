# `asymov check` must refuse this world: a box with a negative size (line 6, column 18).
name: bad-negative-size
static:
  - name: wall
    shapes:
      - box: [1, -2, 1]
