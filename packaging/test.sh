#!/usr/bin/env bash
# Install, build and pass the tests, from a fresh Debian 12 machine (CI runs exactly this).
#  1. the CI build (warnings are errors) and every test: unit, CLI end-to-end, shared suite;
#  2. the headless build (ASYMOV_BUILD_UI=OFF) of the CLI, as the test of the layer boundary,
#     which must plan the default scenario;
#  3. the unit tests again under ASan + UBSan (at -O1: the Eigen-heavy roadmap tests are
#     minutes slower at -O0), the hybrid planner's among them (not its whole-scenario runs);
#  4. the tests that share one collision checker between threads, and the editor's planner
#     worker (ui/session, built without the renderer), under TSan;
#  5. a fuzz smoke: each libFuzzer target of tests/fuzz for 10 s (80 s in all; README "Fuzzing").
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
export CCACHE_DIR="${CCACHE_DIR:-$PWD/build/ccache}"

cmake --preset ci
cmake --build --preset ci
ctest --preset ci

cmake --preset headless -DASYMOV_BUILD_TESTS=OFF -DASYMOV_BUILD_BENCH=OFF
cmake --build --preset headless --target asymov
./build/headless/app/asymov pddl-plan assets/pddl/forklifts/domain.pddl assets/pddl/forklifts/problem.pddl >/dev/null
./build/headless/app/asymov check assets/scenarios/forklifts-blocked/scenario.yaml >/dev/null
./build/headless/app/asymov plan assets/scenarios/forklifts-blocked/scenario.yaml >/dev/null

# The asan test preset sets ASAN_OPTIONS=alloc_dealloc_mismatch=0: libfcl 0.7's RSS mesh
# collision frees, through a BVHModel destructor instantiated in our code, memory libfcl
# allocated with malloc (inside FCL, not ours; everything else stays checked).
cmake --preset asan
cmake --build --preset asan --target asymov_unit_tests asymov_geometry_tests asymov_roadmap_tests \
  asymov_trajectory_tests asymov_hybrid_tests
# The whole-scenario planning runs (unit.Paper.*) are some 30 times slower under ASan at -O1
# (minutes each): they run in the ci stage; the hybrid planner's other tests run here.
ctest --preset asan -E '^unit[.]Paper[.]'

cmake --preset tsan -DASYMOV_BUILD_UI=OFF -DASYMOV_BUILD_SESSION=ON
cmake --build --preset tsan --target asymov_thread_tests asymov_session_tests
ctest --preset tsan

# Fuzz smoke: the fuzz preset (clang, only the engine libraries the targets link), 10 s each.
tests/fuzz/run.sh 10
