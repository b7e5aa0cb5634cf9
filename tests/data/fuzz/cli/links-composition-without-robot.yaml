# forklifts-blocked with the links file fuzz_links_yaml found (tests/data/fuzz/links_yaml/):
# `asymov plan` must stop at its located error (exit 30).
name: fuzz-links-composition-without-robot
world: ../../../../assets/scenarios/forklifts-blocked/world.yaml
domain: ../../../../assets/scenarios/forklifts-blocked/domain.pddl
problem: ../../../../assets/scenarios/forklifts-blocked/problem.pddl
links: ../links_yaml/composition-without-robot.yaml
