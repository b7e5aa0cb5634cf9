# hanoi-p0bis: the compositions (one per forklift and disc, the tines far out so that the larger
# discs below clear the mast) and which support each place of the PDDL is.
compositions:
  - {name: forklift-1-carry-disc-1, robot: forklift-1, object: disc-1, grasp: forks, t: 0.8}
  - {name: forklift-1-carry-disc-2, robot: forklift-1, object: disc-2, grasp: forks, t: 0.8}
  - {name: forklift-1-carry-disc-3, robot: forklift-1, object: disc-3, grasp: forks, t: 0.8}
  - {name: forklift-1-carry-disc-4, robot: forklift-1, object: disc-4, grasp: forks, t: 0.8}
  - {name: forklift-2-carry-disc-1, robot: forklift-2, object: disc-1, grasp: forks, t: 0.8}
  - {name: forklift-2-carry-disc-2, robot: forklift-2, object: disc-2, grasp: forks, t: 0.8}
  - {name: forklift-2-carry-disc-3, robot: forklift-2, object: disc-3, grasp: forks, t: 0.8}
  - {name: forklift-2-carry-disc-4, robot: forklift-2, object: disc-4, grasp: forks, t: 0.8}
positions:
  disc-1-on-peg-1: {supports: [peg-1]}
  disc-1-on-peg-2: {supports: [peg-2]}
  disc-1-on-peg-3: {supports: [peg-3]}
  disc-1-on-top-disc-2: {supports: [disc-2-top]}
  disc-1-on-top-disc-3: {supports: [disc-3-top]}
  disc-1-on-top-disc-4: {supports: [disc-4-top]}
  disc-2-on-peg-1: {supports: [peg-1]}
  disc-2-on-peg-2: {supports: [peg-2]}
  disc-2-on-peg-3: {supports: [peg-3]}
  disc-2-on-top-disc-1: {supports: [disc-1-top]}
  disc-2-on-top-disc-3: {supports: [disc-3-top]}
  disc-2-on-top-disc-4: {supports: [disc-4-top]}
  disc-3-on-peg-1: {supports: [peg-1]}
  disc-3-on-peg-2: {supports: [peg-2]}
  disc-3-on-peg-3: {supports: [peg-3]}
  disc-3-on-top-disc-1: {supports: [disc-1-top]}
  disc-3-on-top-disc-2: {supports: [disc-2-top]}
  disc-3-on-top-disc-4: {supports: [disc-4-top]}
  disc-4-on-peg-1: {supports: [peg-1]}
  disc-4-on-peg-2: {supports: [peg-2]}
  disc-4-on-peg-3: {supports: [peg-3]}
  disc-4-on-top-disc-1: {supports: [disc-1-top]}
  disc-4-on-top-disc-2: {supports: [disc-2-top]}
  disc-4-on-top-disc-3: {supports: [disc-3-top]}
