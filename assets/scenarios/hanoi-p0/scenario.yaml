# Towers of Hanoi P0 (aSyMov thesis): move the 3 discs from peg-1 to peg-3 with one forklift.
name: hanoi-p0
world: world.yaml
domain: domain.pddl
problem: problem.pddl
links: links.yaml
planner: {seed: 1, heuristic: hybrid, strategy: plan-guided}
camera: {eye: [-7, -6, 6], target: [0, 0, 0.6], fov: 45}
