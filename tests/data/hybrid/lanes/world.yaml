# Three small planar robots with a lifting hand, a crate on a stand, a wall: the world of the
# trajectory tests (tests/unit/test_trajectory.cpp) and of the `asymov validate SCENARIO
# PLAN.json` CLI tests (tests/data/plans/lanes-*.json). Metres, radians, z up.
#
# A robot's hand (link "forks") is a plate 0.5 m long from 0.21 m to 0.71 m in front of the
# base frame, 2 cm thick, its bottom at z = 0.09 + lift. The crate (0.2 m cube, frame at the
# centre of its bottom) hangs under the plate: at lift 0.61 the plate's bottom touches the
# crate's top where it stands on the stand (z 0.5 + 0.2), with the robot at x = -0.56.
name: lanes
static:
  - name: stand
    pose: {xyz: [0, 3, 0]}
    shapes: [{box: [0.4, 0.4, 0.5], pose: {xyz: [0, 0, 0.25]}}]
  - name: wall
    pose: {xyz: [3, 3, 0]}
    shapes: [{box: [0.2, 1.0, 1.0], pose: {xyz: [0, 0, 0.5]}}]
robots:
  - name: a
    base: planar
    bounds: {x: [-5, 5], y: [-5, 5]}
    initial: [-3, 3, 0, 0.61]
    links: &links
      - name: body
        shapes: [{box: [0.4, 0.4, 0.4], pose: {xyz: [0, 0, 0.2]}}]
      - name: forks
        shapes: [{box: [0.5, 0.2, 0.02], pose: {xyz: [0.26, 0, 0]}}]
    joints: &joints
      - {name: lift, type: prismatic, parent: body, child: forks,
         origin: {xyz: [0.2, 0, 0.1]}, axis: [0, 0, 1], limits: [0, 0.8]}
  - name: b
    base: planar
    bounds: {x: [-5, 5], y: [-5, 5]}
    initial: [3, -3, 1.5707963267948966, 0]
    links: *links
    joints: *joints
  # Parked just south of the stand, its plate low and pointing west, under the path a crate
  # carried south from the stand takes.
  - name: c
    base: planar
    bounds: {x: [-5, 5], y: [-5, 5]}
    initial: [0.5, 2.45, 3.141592653589793, 0]
    links: *links
    joints: *joints
objects:
  - name: crate
    pose: {xyz: [0, 3, 0.5]}
    shapes: [{box: [0.2, 0.2, 0.2], pose: {xyz: [0, 0, 0.1]}}]
    placements:
      - {support: stand-top, rotation: fixed}
      - {support: floor, rotation: free}
supports:
  - name: floor
    region: {min: [-5, -5], max: [5, 5]}
  - name: stand-top
    body: stand
    frame: {xyz: [0, 3, 0.5]}
    region: {min: [-0.05, -0.05], max: [0.05, 0.05]}
