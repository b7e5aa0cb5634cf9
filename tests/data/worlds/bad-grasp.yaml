# A well-formed world whose grasp sinks the crate 5 cm into the hand (deeper than the 5 mm
# contact tolerance): `asymov check` exits 30.
name: bad-grasp
robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    links:
      - name: chassis
        shapes: [{box: [0.8, 0.5, 0.3], pose: {xyz: [0, 0, 0.15]}}]
      - name: hand
        shapes: [{box: [0.3, 0.3, 0.02]}]
    joints:
      - {name: lift, type: prismatic, parent: chassis, child: hand, origin: {xyz: [0.6, 0, 0.1]}, limits: [0, 1]}
objects:
  - name: crate
    pose: {xyz: [-2, 0, 0.1]}
    shapes: [{box: [0.2, 0.2, 0.2]}]
    grasps:
      - {name: sunk, robot: cart, link: hand, pose: {xyz: [0, 0, 0.06]}}
