# Towers of Hanoi P0bis (aSyMov thesis): move the 4 discs from peg-1 to peg-3 with
# two forklifts.
name: hanoi-p0bis
world: world.yaml
domain: domain.pddl
problem: problem.pddl
links: links.yaml
planner: {seed: 1, heuristic: hybrid, strategy: plan-guided}
camera: {eye: [-7, -6, 6], target: [0, 0, 0.6], fov: 45}
