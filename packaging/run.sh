#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: install what is needed, build (release), run.
# With a display the main job is the editor (issue 7) on the paper's default scenario,
# forklifts-blocked (seed §6, problem 1). Headless it plans that scenario with the hybrid planner,
# replays the plan (symbolic validity and no collision between any bodies), exports its
# video, and screenshots the editor (headless, on EGL) with the plan scrubbed to 60 s.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
cmake --preset release
cmake --build --preset release
sc=assets/scenarios/forklifts-blocked/scenario.yaml
if [[ -n "${DISPLAY:-}" || -n "${WAYLAND_DISPLAY:-}" ]]; then
  exec ./build/release/app/asymov edit "$sc"
fi
mkdir -p out
./build/release/app/asymov plan "$sc" --json out/forklifts-blocked.plan.json \
  --trace out/forklifts-blocked.trace.jsonl
./build/release/app/asymov validate "$sc" out/forklifts-blocked.plan.json
./build/release/app/asymov export-video "$sc" --plan out/forklifts-blocked.plan.json \
  -o out/forklifts-blocked.mp4
./build/release/app/asymov edit "$sc" --headless --size 1280x720 --do "run; scrub 60" \
  --screenshot out/forklifts-blocked-editor.png
echo "wrote out/forklifts-blocked.plan.json, out/forklifts-blocked.trace.jsonl," \
  "out/forklifts-blocked.mp4, out/forklifts-blocked-editor.png"
