# aSyMov paper, problem 2 (seed §6, Fig. 3 e): the goal of problem 1, with a locked door in
# the passage, a magnetic key, a key-position and a door-position.
# The PDDL domain, problem and links come with the hybrid planner.
name: forklifts-door
world: world.yaml
planner: {seed: 1, heuristic: hybrid, strategy: plan-guided}
camera: {eye: [0, -11, 9], target: [0, 0, 0.5], fov: 45}
