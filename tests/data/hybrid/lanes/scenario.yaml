# The lanes world with a tiny PDDL task (each robot goes to its goal position): for the
# `asymov validate SCENARIO PLAN.json` CLI tests. No links file: validate reads none.
name: lanes
world: world.yaml
domain: domain.pddl
problem: problem.pddl
