# aSyMov paper, problem 2 (seed §6, Fig. 3 e): the goal of problem 1, with a locked door in
# the passage, a magnetic key, a key-position and a door-position.
# domain.pddl and problem.pddl: gen-pddl's basic problem plus the key and the door; links.yaml
# gives key-position, door-position and (door-open) their geometric meaning.
name: forklifts-door
world: world.yaml
domain: domain.pddl
problem: problem.pddl
links: links.yaml
planner: {seed: 1, heuristic: hybrid, strategy: plan-guided}
camera: {eye: [0, -11, 9], target: [0, 0, 0.5], fov: 45}
