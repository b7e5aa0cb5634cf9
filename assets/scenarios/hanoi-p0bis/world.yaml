# Towers of Hanoi with physical discs (P0bis, after the aSyMov thesis): 4 discs of
# different radii start stacked on peg-1 (largest at the bottom) and are moved by
# two forklifts, one on each side of the pegs. A peg is a stand (a rail 0.2 m wide, 0.5 m high); a disc is a slab
# on a rib 0.2 m wide along x, so a forklift's tines (|y| in [0.15, 0.25]) slide under the
# slab on either side of the rib. Each disc's top is a support for the next disc. That a disc
# may rest only on a larger disc or an empty peg is the PDDL's rule; the geometry lets any
# disc sit centred on any support. Metres, radians; z up. See assets/README.md.
name: hanoi-p0bis

static:
  - name: outer-walls
    shapes:
      - {box: [8.4, 0.2, 1.5], pose: {xyz: [0, 4.1, 0.75]}, color: [0.62, 0.62, 0.66]}
      - {box: [8.4, 0.2, 1.5], pose: {xyz: [0, -4.1, 0.75]}, color: [0.62, 0.62, 0.66]}
      - {box: [0.2, 8.0, 1.5], pose: {xyz: [4.1, 0, 0.75]}, color: [0.62, 0.62, 0.66]}
      - {box: [0.2, 8.0, 1.5], pose: {xyz: [-4.1, 0, 0.75]}, color: [0.62, 0.62, 0.66]}
  - name: peg-1
    pose: {xyz: [0, -2.0, 0]}
    shapes:
      - {box: [0.6, 0.2, 0.5], pose: {xyz: [0, 0, 0.25]}, color: [0.35, 0.3, 0.28]}
  - name: peg-2
    pose: {xyz: [0, 0.0, 0]}
    shapes:
      - {box: [0.6, 0.2, 0.5], pose: {xyz: [0, 0, 0.25]}, color: [0.35, 0.3, 0.28]}
  - name: peg-3
    pose: {xyz: [0, 2.0, 0]}
    shapes:
      - {box: [0.6, 0.2, 0.5], pose: {xyz: [0, 0, 0.25]}, color: [0.35, 0.3, 0.28]}

# The forklift of forklifts-blocked: planar base and a prismatic lift (assets/README.md).
robots:
  - name: forklift-1
    base: planar
    bounds: {x: [-3.8, 3.8], y: [-3.8, 3.8]}
    initial: [-2.5, 0.0, 0.0, 0.0]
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
    bounds: {x: [-3.8, 3.8], y: [-3.8, 3.8]}
    initial: [2.5, 0.0, 3.141592653589793, 0.0]
    links: *forklift_links
    joints: *forklift_joints

# disc-1 is the smallest. Frames at the centre of the rib's bottom face; the top support sits
# on the slab (0.18 m up). Grasps put the disc on the tines, slab bottom on the tine tops,
# anywhere from radius + 0.06 (clear of the carriage) to 0.8 m out along them. Lifting a disc
# off a stack needs it far enough out that the larger discs below clear the mast.
# The forks back out 1.4 m (the approach), past the two largest radii (0.65 + 0.55 m), so a
# disc lifted off a stack clears the disc below where its lift joins the roadmap.
objects:
  - name: disc-1
    pose: {xyz: [0, -2.0, 1.04]}
    symmetry: 2
    shapes:
      - {cylinder: {radius: 0.35, length: 0.08}, pose: {xyz: [0, 0, 0.14]}, color: [0.85, 0.25, 0.25]}
      - {box: [0.56, 0.2, 0.1], pose: {xyz: [0, 0, 0.05]}, color: [0.3, 0.3, 0.3]}
    grasps:
      - {name: forks, robots: [forklift-1, forklift-2], link: forks, pose: {xyz: [0, 0, -0.06]},
         family: {type: translation, axis: [1, 0, 0], range: [0.44, 0.8]},
         approach: [-1.4, 0, -0.01], lift: 0.03}
    placements:
      - {supports: [peg-1, peg-2, peg-3, disc-2-top, disc-3-top, disc-4-top], rotation: fixed}
    supports:
      - {name: disc-1-top, frame: {xyz: [0, 0, 0.18]}, radius: 0.02}
  - name: disc-2
    pose: {xyz: [0, -2.0, 0.86]}
    symmetry: 2
    shapes:
      - {cylinder: {radius: 0.45, length: 0.08}, pose: {xyz: [0, 0, 0.14]}, color: [0.25, 0.6, 0.85]}
      - {box: [0.72, 0.2, 0.1], pose: {xyz: [0, 0, 0.05]}, color: [0.3, 0.3, 0.3]}
    grasps:
      - {name: forks, robots: [forklift-1, forklift-2], link: forks, pose: {xyz: [0, 0, -0.06]},
         family: {type: translation, axis: [1, 0, 0], range: [0.51, 0.8]},
         approach: [-1.4, 0, -0.01], lift: 0.03}
    placements:
      - {supports: [peg-1, peg-2, peg-3, disc-1-top, disc-3-top, disc-4-top], rotation: fixed}
    supports:
      - {name: disc-2-top, frame: {xyz: [0, 0, 0.18]}, radius: 0.02}
  - name: disc-3
    pose: {xyz: [0, -2.0, 0.68]}
    symmetry: 2
    shapes:
      - {cylinder: {radius: 0.55, length: 0.08}, pose: {xyz: [0, 0, 0.14]}, color: [0.3, 0.75, 0.35]}
      - {box: [0.88, 0.2, 0.1], pose: {xyz: [0, 0, 0.05]}, color: [0.3, 0.3, 0.3]}
    grasps:
      - {name: forks, robots: [forklift-1, forklift-2], link: forks, pose: {xyz: [0, 0, -0.06]},
         family: {type: translation, axis: [1, 0, 0], range: [0.61, 0.8]},
         approach: [-1.4, 0, -0.01], lift: 0.03}
    placements:
      - {supports: [peg-1, peg-2, peg-3, disc-1-top, disc-2-top, disc-4-top], rotation: fixed}
    supports:
      - {name: disc-3-top, frame: {xyz: [0, 0, 0.18]}, radius: 0.02}
  - name: disc-4
    pose: {xyz: [0, -2.0, 0.50]}
    symmetry: 2
    shapes:
      - {cylinder: {radius: 0.65, length: 0.08}, pose: {xyz: [0, 0, 0.14]}, color: [0.8, 0.5, 0.85]}
      - {box: [1.04, 0.2, 0.1], pose: {xyz: [0, 0, 0.05]}, color: [0.3, 0.3, 0.3]}
    grasps:
      - {name: forks, robots: [forklift-1, forklift-2], link: forks, pose: {xyz: [0, 0, -0.06]},
         family: {type: translation, axis: [1, 0, 0], range: [0.71, 0.8]},
         approach: [-1.4, 0, -0.01], lift: 0.03}
    placements:
      - {supports: [peg-1, peg-2, peg-3, disc-1-top, disc-2-top, disc-3-top], rotation: fixed}
    supports:
      - {name: disc-4-top, frame: {xyz: [0, 0, 0.18]}, radius: 0.02}

supports:
  - name: floor
    region: {min: [-3.8, -3.8], max: [3.8, 3.8]}
  - name: peg-1
    body: peg-1
    frame: {xyz: [0, -2.0, 0.5]}
    region: {min: [-0.02, -0.02], max: [0.02, 0.02]}
  - name: peg-2
    body: peg-2
    frame: {xyz: [0, 0.0, 0.5]}
    region: {min: [-0.02, -0.02], max: [0.02, 0.02]}
  - name: peg-3
    body: peg-3
    frame: {xyz: [0, 2.0, 0.5]}
    region: {min: [-0.02, -0.02], max: [0.02, 0.02]}
