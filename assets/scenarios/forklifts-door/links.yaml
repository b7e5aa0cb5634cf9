# The links of problem 2: `asymov gen-pddl`'s compositions, the meaning of the specific
# positions and the geometric effect of the symbolic fact (door-open).
compositions:
  - {name: forklift-1-carry-flat-box, robot: forklift-1, object: flat-box, grasp: forks}
  - {name: forklift-2-carry-flat-box, robot: forklift-2, object: flat-box, grasp: forks}
positions:
  flat-box-goal: {supports: [table-left]}
  forklift-1-at-key: {zone: key-position}
  forklift-2-at-key: {zone: key-position}
  forklift-1-at-door: {zone: door-position}
  forklift-2-at-door: {zone: door-position}
facts:
  # While the door is open it stands aside on support door-open; closed, where the world puts it.
  - {fact: (door-open), object: door, support: door-open}
goals:
  flat-box: {supports: [table-left]}
