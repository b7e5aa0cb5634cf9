# A small world using every part of the world format (tests/unit/test_scenario.cpp counts it;
# `asymov check` must find it collision-free). Units: metres, radians; z up.
name: workshop
static:
  - name: floor_slab
    pose: {xyz: [0, 0, -0.05]}
    shapes:
      - box: [10, 10, 0.1]
  - name: table
    pose: {xyz: [2, 0, 0]}
    shapes:
      - box: [1.2, 0.8, 0.05]
        pose: {xyz: [0, 0, 0.725]}
        color: [0.6, 0.4, 0.2]
      - cylinder: {radius: 0.03, length: 0.7}
        pose: {xyz: [0.5, 0.3, 0.35]}
  - name: sculpture
    pose: {xyz: [-3, 3, 0.5], rpy: [0, 0, 0.5]}
    shapes:
      - mesh: ../meshes/cube.stl
      - mesh: ../meshes/block.obj
        scale: 2
        pose: {xyz: [0, 0, 0.6], quat: [0, 0, 0.7071067811865476, 0.7071067811865476]}
    visual:
      - sphere: 0.7
robots:
  - name: cart
    base: planar
    bounds: {x: [-4, 4], y: [-4, 4]}
    initial: [0, -2, 0, 0.1]
    links:
      - name: chassis
        shapes:
          - box: [0.8, 0.5, 0.3]
            pose: {xyz: [0, 0, 0.15]}
      - name: hand
        shapes:
          - box: [0.3, 0.3, 0.02]
    joints:
      - name: lift
        type: prismatic
        parent: chassis
        child: hand
        origin: {xyz: [0.55, 0, 0.1]}
        axis: [0, 0, 2]
        limits: [0, 1.2]
  - name: arm
    base: fixed
    base_origin: {xyz: [-2, 0, 0]}
    links:
      - name: base
        shapes: [{cylinder: {radius: 0.15, length: 0.2}, pose: {xyz: [0, 0, 0.1]}}]
      - name: hand
        shapes: [{box: [0.3, 0.3, 0.02]}]
      - name: upper
        shapes: [{capsule: {radius: 0.05, length: 0.6}, pose: {xyz: [0, 0, 0.35]}}]
    joints:
      - {name: wrist, type: fixed, parent: upper, child: hand, origin: {xyz: [0, 0, 0.7]}}
      - name: shoulder
        type: revolute
        parent: base
        child: upper
        origin: {xyz: [0, 0, 0.2], rpy: [0.1, 0.2, 0.3]}
        axis: [0, 1, 0]
        limits: [-1.5, 1.5]
objects:
  - name: crate
    pose: {xyz: [2.2, 0, 0.85]}
    shapes: [{box: [0.2, 0.2, 0.2]}]
    grasps:
      - name: top
        robots: [cart, arm]
        link: hand
        pose: {xyz: [0, 0, 0.11]}
      - name: turn
        robot: arm
        link: hand
        pose: {xyz: [0, 0, 0.11]}
        family: {type: rotation, axis: [0, 0, 1], range: [-3.14, 3.14]}
    placements:
      - {name: on_table, support: table_top, rest: {xyz: [0, 0, 0.1]}}
      - {supports: [floor, tray_top], rest: {xyz: [0, 0, 0.1]}}
  - name: tray
    pose: {xyz: [0, 2, 0.025]}
    shapes: [{box: [0.6, 0.4, 0.05]}]
    supports:
      - name: tray_top
        frame: {xyz: [0, 0, 0.025]}
        region: {min: [-0.3, -0.2], max: [0.3, 0.2]}
    placements: [{support: floor, rest: {xyz: [0, 0, 0.025]}}]
  - name: cup
    pose: {xyz: [0, 2, 0.1], axis_angle: [0, 0, 1, 0]}
    shapes: [{mesh: ../meshes/block.obj}]
    placements: [{support: tray_top, rest: {xyz: [0, 0, 0.05]}, rotation: fixed}]
supports:
  - name: table_top
    body: table
    frame: {xyz: [2, 0, 0.75]}
    region: {min: [-0.6, -0.4], max: [0.6, 0.4]}
  - name: floor
    body: floor_slab
    region: {min: [-5, -5], max: [5, 5]}
  - name: stool
    frame: {xyz: [-1, -3, 0.4]}
    radius: 0.2
zones:
  - name: loading
    frame: {xyz: [0, -2, 0]}
    region: {min: [-1, -1], max: [1, 1]}
allowed_collisions:
  - [arm/base, floor_slab]
  - [cart/chassis, floor_slab]
