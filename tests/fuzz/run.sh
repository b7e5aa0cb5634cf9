#!/usr/bin/env bash
# Builds the fuzz preset and runs libFuzzer targets for SECONDS each (README "Fuzzing").
#
#   tests/fuzz/run.sh SECONDS [TARGET...]     # default: every target, one after the other
#
# TARGET is pddl_domain pddl_problem world_yaml scenario_yaml links_yaml omplapp_cfg plan_json
# mesh_file
# (the executables are build/fuzz/tests/fuzz/fuzz_TARGET). The corpora live in
# build/fuzz/corpus/TARGET/ (kept between runs, so they grow): seeded on every run from the
# files of assets/, tests/data/ and ../shared/benchmarks/ of the right kind, and from the
# regression inputs tests/data/fuzz/TARGET/. Crashes, timeouts, leaks and out-of-memory inputs
# are written to build/fuzz/crashes/TARGET/; each should become a regression input in
# tests/data/fuzz/TARGET/ (tests/data/fuzz/README.md). Exit status: 0 when no target found
# anything, 1 otherwise, 2 on a bad command line.
# Environment: FUZZ_JOBS=N runs N targets at once (default 1); FUZZ_NO_BUILD=1 skips the build.
set -euo pipefail
cd "$(dirname "$0")/../.."

ALL=(pddl_domain pddl_problem world_yaml scenario_yaml links_yaml omplapp_cfg plan_json mesh_file)
if [ $# -lt 1 ] || ! [[ $1 =~ ^[0-9]+$ ]] || [ "$1" -lt 1 ]; then
  echo "usage: tests/fuzz/run.sh SECONDS [TARGET...]   (targets: ${ALL[*]})" >&2
  exit 2
fi
SECONDS_EACH=$1
shift
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=("${ALL[@]}")
for t in "${TARGETS[@]}"; do
  [[ " ${ALL[*]} " == *" $t "* ]] || { echo "run.sh: unknown target '$t' (${ALL[*]})" >&2; exit 2; }
done

if [ -z "${FUZZ_NO_BUILD:-}" ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
fi

BUILD=build/fuzz
SHARED=../shared/benchmarks
seed_files() {  # the seed files of one target, one a line
  local roots=(assets tests/data)
  [ -d "$SHARED" ] && roots+=("$SHARED")
  case $1 in
    pddl_domain) find "${roots[@]}" -name '*.pddl' -exec grep -liE '\(define[[:space:]]*\(domain' {} + ;;
    world_yaml) find "${roots[@]}" -name '*.yaml' ! -name 'links*.yaml' ! -name 'scenario*.yaml' ;;
    scenario_yaml) find "${roots[@]}" -name '*.yaml' ! -name 'links*.yaml' ;;
    links_yaml) find "${roots[@]}" -name 'links*.yaml' ;;
    omplapp_cfg) find "${roots[@]}" -name '*.cfg' ;;
    plan_json) find "${roots[@]}" -name '*.json' ;;
    mesh_file) find "${roots[@]}" -type f -size -64k \( -iname '*.obj' -o -iname '*.stl' -o -iname '*.ply' \
                 -o -iname '*.dae' -o -iname '*.gltf' -o -iname '*.glb' \) ;;
    pddl_problem) ;;  # below: pairs of domain + problem
  esac 2>/dev/null || true
}
# The seeds go into the corpus under their content's hash (a rerun adds nothing twice).
seed() {  # DIR FILE-OR-STDIN
  local dir=$1 tmp
  tmp=$(mktemp)
  cat >"$tmp"
  mv "$tmp" "$dir/seed-$(sha1sum "$tmp" 2>/dev/null | cut -c1-16 || sha1sum <"$dir/$(basename "$tmp")" | cut -c1-16)" 2>/dev/null || true
}
seed() {  # TARGET DIR
  local t=$1 dir=$2 f
  while IFS= read -r f; do
    [ -f "$f" ] || continue
    if [ "$t" = omplapp_cfg ]; then  # the harness's sandbox holds robot.obj and env.obj
      sed -E 's/^(robot[[:space:]]*=).*/\1 robot.obj/; s/^(world[[:space:]]*=).*/\1 env.obj/' "$f"
    elif [ "$t" = mesh_file ]; then  # the first byte names the file (harness.hpp kMeshNames)
      case ${f,,} in
        *.obj) printf ' ' ;; *.stl) printf '"' ;; *.ply) printf '$' ;; *.dae) printf '&' ;;
        *.gltf) printf '(' ;; *.glb) printf '*' ;;
      esac
      cat "$f"
    else
      cat "$f"
    fi | { h=$(tee "$dir/.seed" | sha1sum | cut -c1-16); mv "$dir/.seed" "$dir/seed-$h"; }
  done < <(seed_files "$t")
  if [ "$t" = pddl_problem ]; then  # each problem after the domain of its folder
    local roots=(assets tests/data)
    [ -d "$SHARED" ] && roots+=("$SHARED")
    while IFS= read -r f; do
      local d
      d=$(dirname "$f")/domain.pddl
      [ -f "$d" ] && [ "$d" != "$f" ] || continue
      { cat "$d"; printf '\n;;@@problem@@\n'; cat "$f"; } |
        { h=$(tee "$dir/.seed" | sha1sum | cut -c1-16); mv "$dir/.seed" "$dir/seed-$h"; }
    done < <(find "${roots[@]}" -name '*.pddl' ! -name 'domain*.pddl' 2>/dev/null |
             xargs -r grep -liE '\(define[[:space:]]*\(problem' | head -400)
  fi
  if [ "$t" = omplapp_cfg ]; then  # a minimal valid problem, whether or not ../shared is there
    printf '[problem]\nname = tiny\nrobot = robot.obj\nworld = env.obj\n%s\n' \
      "$(for p in start goal; do for c in x y z theta axis.x axis.y axis.z; do
           v=0; [ "$c" = axis.x ] && v=1; [ "$p.$c" = goal.x ] && v=6; echo "$p.$c = $v"; done; done
         for c in x y z; do echo "volume.min.$c = -10"; echo "volume.max.$c = 10"; done)" \
      >"$dir/seed-minimal"
  fi
  if [ "$t" = mesh_file ]; then  # an importer reply (odd first byte): a tetrahedron's 4 triangles
    {
      printf '\001\061\110\123\115'; head -c 12 /dev/zero              # mode, magic, status...
      printf '\004'; head -c 7 /dev/zero; printf '\004'; head -c 15 /dev/zero  # 4 vertices, 4 triangles
      z() { head -c $((8 * $1)) /dev/zero; }
      one() { printf '\000\000\000\000\000\000\360\077'; }  # 1.0, little-endian
      z 3; one; z 2; z 1; one; z 1; z 2; one                     # (0 0 0) (1 0 0) (0 1 0) (0 0 1)
      for i in 0 2 1 0 1 3 0 3 2 1 2 3; do printf "\\$(printf %03o "$i")\000\000\000"; done
    } >"$dir/seed-reply-tetra"
  fi
  if [ -d "tests/data/fuzz/$t" ]; then
    for f in "tests/data/fuzz/$t"/*; do
      [ -f "$f" ] && cp "$f" "$dir/regression-$(basename "$f")"
    done
  fi
  return 0
}
max_len() {
  case $1 in
    pddl_domain | pddl_problem) echo 16384 ;;
    omplapp_cfg) echo 4096 ;;
    plan_json) echo 65536 ;;
    *) echo 16384 ;;
  esac
}

run_one() {
  local t=$1 corpus=$BUILD/corpus/$1 crashes=$BUILD/crashes/$1 log=$BUILD/logs/$1.log
  mkdir -p "$corpus" "$crashes" "$BUILD/logs"
  seed "$t" "$corpus"
  local n
  n=$(find "$corpus" -type f | wc -l)
  echo "== fuzz_$t: ${SECONDS_EACH}s, corpus $n files, log $log"
  local rc=0
  "$BUILD/tests/fuzz/fuzz_$t" -max_total_time="$SECONDS_EACH" -max_len="$(max_len "$t")" \
    -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$crashes/" "$corpus" >"$log" 2>&1 || rc=$?
  grep -E '^#[0-9]+.*(DONE|pulse)|stat::number_of_executed_units|stat::average_exec_per_sec|cov:' "$log" |
    tail -3 | sed "s/^/   fuzz_$t: /"
  if [ $rc -ne 0 ]; then
    echo "!! fuzz_$t found a problem (exit $rc): $(ls -t "$crashes" | head -1) — see $log" >&2
    grep -E 'ERROR|SUMMARY|runtime error|contract broken' "$log" | head -5 >&2
    return 1
  fi
}

failed=0
if [ "${FUZZ_JOBS:-1}" -gt 1 ]; then
  pids=()
  for t in "${TARGETS[@]}"; do
    run_one "$t" &
    pids+=($!)
    while [ "$(jobs -rp | wc -l)" -ge "$FUZZ_JOBS" ]; do sleep 1; done
  done
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
else
  for t in "${TARGETS[@]}"; do run_one "$t" || failed=1; done
fi
exit $failed
