#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: install what is needed, build (release), run.
# Until the hybrid planner and the editor exist (issues 4-7) the main job checks the paper's
# default scenario (forklifts-blocked: geometry, grasps, initial state), plans the bundled
# forklift example symbolically and validates the plan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
cmake --preset release
cmake --build --preset release
./build/release/app/asymov check assets/scenarios/forklifts-blocked/scenario.yaml
ex=assets/pddl/forklifts
mkdir -p out
./build/release/app/asymov pddl-plan "$ex/domain.pddl" "$ex/problem.pddl" --plan out/forklifts.plan --stats
./build/release/app/asymov validate "$ex/domain.pddl" "$ex/problem.pddl" out/forklifts.plan
