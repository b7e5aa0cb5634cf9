# `asymov check` must refuse this world: line 7 is indented by 3 where its list is at 2.
name: bad-syntax
static:
  - name: a
    shapes:
      - box: [1, 1, 1]
   - name: b
