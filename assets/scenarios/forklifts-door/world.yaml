# Problem 2 of the aSyMov paper (seed §6, Fig. 3 e-g): the world of problem 1 with a door
# (closed) instead of the big-box in the passage, a magnetic key on a stand, and two zones
# where a forklift must stand: key-position (to get the key) and door-position (to open the
# door). Metres, radians; z up. assets/README.md documents the format and the checks.
name: forklifts-door

static:
  - name: outer-walls
    shapes:
      - {box: [12.4, 0.2, 2.0], pose: {xyz: [0, 4.1, 1.0]}, color: [0.62, 0.62, 0.66]}
      - {box: [12.4, 0.2, 2.0], pose: {xyz: [0, -4.1, 1.0]}, color: [0.62, 0.62, 0.66]}
      - {box: [0.2, 8.0, 2.0], pose: {xyz: [6.1, 0, 1.0]}, color: [0.62, 0.62, 0.66]}
      - {box: [0.2, 8.0, 2.0], pose: {xyz: [-6.1, 0, 1.0]}, color: [0.62, 0.62, 0.66]}
  # The dividing wall, x in [-0.1, 0.1]: passage y in [-3.0, -1.7], window y in [1.0, 1.8]
  # between z 0.8 (the sill, a support) and z 1.6.
  - name: wall
    shapes:
      - {box: [0.2, 1.0, 2.0], pose: {xyz: [0, -3.5, 1.0]}, color: [0.78, 0.76, 0.72]}
      - {box: [0.2, 2.7, 2.0], pose: {xyz: [0, -0.35, 1.0]}, color: [0.78, 0.76, 0.72]}
      - {box: [0.2, 0.8, 0.8], pose: {xyz: [0, 1.4, 0.4]}, color: [0.78, 0.76, 0.72]}
      - {box: [0.2, 0.8, 0.4], pose: {xyz: [0, 1.4, 1.8]}, color: [0.78, 0.76, 0.72]}
      - {box: [0.2, 2.2, 2.0], pose: {xyz: [0, 2.9, 1.0]}, color: [0.78, 0.76, 0.72]}
  - name: table-left
    pose: {xyz: [-4.0, 2.5, 0]}
    shapes: &table
      - {box: [0.7, 1.0, 0.05], pose: {xyz: [0, 0, 0.575]}, color: [0.55, 0.38, 0.22]}
      - {box: [0.06, 0.06, 0.55], pose: {xyz: [0.3, 0.45, 0.275]}, color: [0.45, 0.3, 0.18]}
      - {box: [0.06, 0.06, 0.55], pose: {xyz: [0.3, -0.45, 0.275]}, color: [0.45, 0.3, 0.18]}
      - {box: [0.06, 0.06, 0.55], pose: {xyz: [-0.3, 0.45, 0.275]}, color: [0.45, 0.3, 0.18]}
      - {box: [0.06, 0.06, 0.55], pose: {xyz: [-0.3, -0.45, 0.275]}, color: [0.45, 0.3, 0.18]}
  - name: table-right
    pose: {xyz: [4.0, 2.5, 0]}
    shapes: *table
  - name: cabinet
    pose: {xyz: [-4.5, -2.5, 0]}
    shapes:
      - {box: [1.0, 1.5, 1.5], pose: {xyz: [0, 0, 0.75]}, color: [0.35, 0.45, 0.55]}
  - name: shelf
    pose: {xyz: [4.5, -0.5, 0]}
    shapes:
      - {box: [0.8, 2.0, 0.04], pose: {xyz: [0, 0, 0.6]}, color: [0.5, 0.5, 0.45]}
      - {box: [0.8, 2.0, 0.04], pose: {xyz: [0, 0, 1.2]}, color: [0.5, 0.5, 0.45]}
      - {box: [0.8, 2.0, 0.04], pose: {xyz: [0, 0, 1.78]}, color: [0.5, 0.5, 0.45]}
      - {box: [0.8, 0.04, 1.8], pose: {xyz: [0, 0.98, 0.9]}, color: [0.45, 0.45, 0.4]}
      - {box: [0.8, 0.04, 1.8], pose: {xyz: [0, -0.98, 0.9]}, color: [0.45, 0.45, 0.4]}

  - name: key-stand
    pose: {xyz: [-5.5, 0.0, 0]}
    shapes:
      - {box: [0.4, 0.4, 1.0], pose: {xyz: [0, 0, 0.5]}, color: [0.3, 0.3, 0.5]}

# Two identical forklifts: a planar base (x, y, θ) and a prismatic lift carrying the forks.
# Base frame: centre of the chassis on the floor, x forward. Footprint 1.0 m wide; from the
# chassis back (x = -0.6) to the tine tips (x = 1.54).
robots:
  - name: forklift-1
    base: planar
    bounds: {x: [-5.8, 5.8], y: [-3.8, 3.8]}
    initial: [-3.0, 0.0, 0.0, 0.0]
    links: &forklift_links
      - name: chassis
        shapes:
          - {box: [1.2, 1.0, 0.6], pose: {xyz: [0, 0, 0.35]}, color: [0.95, 0.7, 0.1]}
          - {box: [0.6, 0.9, 0.8], pose: {xyz: [-0.2, 0, 1.05]}, color: [0.2, 0.2, 0.22, 0.9]}
          - {box: [0.1, 0.9, 1.9], pose: {xyz: [0.65, 0, 1.0]}, color: [0.3, 0.3, 0.32]}
      - name: forks
        shapes:
          - {box: [0.04, 0.8, 0.4], pose: {xyz: [0.02, 0, 0.2]}, color: [0.25, 0.25, 0.27]}
          - {box: [0.8, 0.1, 0.04], pose: {xyz: [0.44, 0.2, 0.02]}, color: [0.25, 0.25, 0.27]}
          - {box: [0.8, 0.1, 0.04], pose: {xyz: [0.44, -0.2, 0.02]}, color: [0.25, 0.25, 0.27]}
    joints: &forklift_joints
      - {name: lift, type: prismatic, parent: chassis, child: forks,
         origin: {xyz: [0.7, 0, 0.05]}, axis: [0, 0, 1], limits: [0, 1.3]}
  - name: forklift-2
    base: planar
    bounds: {x: [-5.8, 5.8], y: [-3.8, 3.8]}
    initial: [3.0, 0.5, 3.141592653589793, 0.0]
    links: *forklift_links
    joints: *forklift_joints

# Boxes stand on runners (a pallet): the tines (|y| in [0.15, 0.25] of the fork frame) slide
# between the centre runner (|y| <= 0.1) and the side runners (|y| >= 0.27) under the slab.
# An object's frame is the centre of its bottom face.
objects:
  - name: flat-box
    pose: {xyz: [4.0, 2.5, 0.6]}          # on table-right
    symmetry: 2                           # forked from either end
    shapes:
      - {box: [0.6, 0.6, 0.1], pose: {xyz: [0, 0, 0.15]}, color: [0.8, 0.55, 0.3]}
      - {box: [0.6, 0.2, 0.1], pose: {xyz: [0, 0, 0.05]}, color: [0.6, 0.4, 0.2]}
      - {box: [0.6, 0.03, 0.1], pose: {xyz: [0, 0.285, 0.05]}, color: [0.6, 0.4, 0.2]}
      - {box: [0.6, 0.03, 0.1], pose: {xyz: [0, -0.285, 0.05]}, color: [0.6, 0.4, 0.2]}
    grasps:
      # On the tines, slab bottom on the tine tops (z 0.04 - 0.1 runners), anywhere from
      # 0.36 to 0.52 m along them (a one-parameter family).
      - name: forks
        robots: [forklift-1, forklift-2]
        link: forks
        pose: {xyz: [0, 0, -0.06]}
        family: {type: translation, axis: [1, 0, 0], range: [0.36, 0.52]}
        # In: tines 1 cm low, 0.9 m back (clear of the pallet); out: lifted 3 cm.
        approach: [-0.9, 0, -0.01]
        lift: 0.03
    placements:
      - {support: floor, rotation: free}
      - {supports: [table-left, table-right, window], rotation: fixed}
  # A sliding door: closed, it fills the passage (1 cm from each side); open, it has slid
  # straight down into a slot under the floor (support door-open), clear of the passage.
  - name: door
    pose: {xyz: [0, -2.35, 0]}
    shapes:
      - {box: [0.1, 1.28, 2.0], pose: {xyz: [0, 0, 1.0]}, color: [0.55, 0.2, 0.15]}
    placements:
      - {supports: [door-closed, door-open], rotation: fixed}
  # The magnetic key: symbolic for the planner (have-magnetic-key), drawn on its stand.
  - name: key
    pose: {xyz: [-5.5, 0.0, 1.0]}
    shapes:
      - {box: [0.2, 0.1, 0.05], pose: {xyz: [0, 0, 0.025]}, color: [0.9, 0.85, 0.2]}
    placements:
      - {support: key-stand, rotation: free}

supports:
  - name: floor
    region: {min: [-5.8, -3.8], max: [5.8, 3.8]}
  # Object frames must land within a few cm of the centre: the boxes are nearly as wide as
  # the table tops and the window.
  - name: table-left
    body: table-left
    frame: {xyz: [-4.0, 2.5, 0.6]}
    region: {min: [-0.05, -0.2], max: [0.05, 0.2]}
  - name: table-right
    body: table-right
    frame: {xyz: [4.0, 2.5, 0.6]}
    region: {min: [-0.05, -0.2], max: [0.05, 0.2]}
  - name: window
    body: wall
    frame: {xyz: [0, 1.4, 0.8]}
    region: {min: [-0.05, -0.08], max: [0.05, 0.08]}
  - name: door-closed
    frame: {xyz: [0, -2.35, 0]}
    region: {min: [0, 0], max: [0, 0]}
  - name: door-open
    frame: {xyz: [0, -2.35, -2.05]}
    region: {min: [0, 0], max: [0, 0]}
  - name: key-stand
    body: key-stand
    frame: {xyz: [-5.5, 0.0, 1.0]}
    region: {min: [-0.1, -0.1], max: [0.1, 0.1]}

# Where a forklift's base frame must be to use the key stand and the door.
zones:
  - name: key-position
    frame: {xyz: [-3.6, 0.0, 0]}
    region: {min: [-0.3, -0.3], max: [0.3, 0.3]}
  - name: door-position
    frame: {xyz: [-2.2, -1.0, 0]}
    region: {min: [-0.3, -0.3], max: [0.3, 0.3]}
