# Towers of Hanoi P0bis (aSyMov thesis): move the 4 discs from peg-1 to peg-3 with
# two forklifts. The PDDL domain, problem and links come with the hybrid planner.
name: hanoi-p0bis
world: world.yaml
planner: {seed: 1, heuristic: hybrid, strategy: plan-guided}
camera: {eye: [-7, -6, 6], target: [0, 0, 0.6], fov: 45}
