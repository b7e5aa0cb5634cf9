# `asymov check` must refuse this world with exit 32: its mesh file does not exist (line 6).
name: bad-missing-mesh
static:
  - name: statue
    shapes:
      - mesh: ../meshes/no-such-mesh.stl
