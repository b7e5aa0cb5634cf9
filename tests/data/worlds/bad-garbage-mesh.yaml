# `asymov check` must refuse this world with exit 30: its mesh file is not a mesh (line 6).
name: bad-garbage-mesh
static:
  - name: statue
    shapes:
      - mesh: ../meshes/garbage.stl
