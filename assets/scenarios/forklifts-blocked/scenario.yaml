# aSyMov paper, problem 1 (seed §6, Fig. 3 a): bring flat-box from table-right to table-left;
# big-box blocks the passage, the window lets the box through but no forklift.
# The PDDL domain, problem and links come with the hybrid planner.
name: forklifts-blocked
world: world.yaml
planner: {seed: 1, heuristic: hybrid, strategy: plan-guided}
camera: {eye: [0, -11, 9], target: [0, 0, 0.5], fov: 45}
