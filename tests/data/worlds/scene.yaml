# A scenario bundle naming the world of valid.yaml (no PDDL: `asymov check` checks the world).
name: workshop-scene
description: the workshop world of valid.yaml with planner defaults and a camera
world: valid.yaml
planner: {seed: 7, heuristic: symbolic, strategy: uniform}
camera: {eye: [5, -5, 4], target: [0, 0, 0.5], fov: 50}
