#!/usr/bin/env bash
# asymov's three binaries (app/face.hpp): the PDDL commands run in `asymov` itself and load
# none of the libraries of the other commands (README "CLI memory"); the others are handed on
# to the binary that runs them; without that binary, a clear error. Registered by
# tests/CMakeLists.txt (label "cli"), run in tests/data.
#
#   faces_test.sh ASYMOV CASE
#
# CASE  pddl_libraries      pddl-plan, validate DOMAIN PROBLEM PLAN and --version: none of the
#                           libraries below, checked with the dynamic loader's own log
#       geometry_libraries  check SCENARIO: FCL (handed on to asymov-geometry), no GL, no FFmpeg
#       ui_libraries        render --help: FFmpeg (handed on to asymov-ui); with the UI only
#       missing_face        asymov alone in a folder: --help lists every command, pddl-plan
#                           runs, check fails with exit 40 and names asymov-geometry
set -u

die() {
  echo "faces_test.sh: $*" >&2
  exit 1
}

[ "$#" -eq 2 ] || die "usage: faces_test.sh ASYMOV CASE"
asymov=$1
case_name=$2
TMP=$(mktemp -d "${TMPDIR:-/tmp}/asymov-faces.XXXXXX") || die "cannot create a temporary dir"
trap 'rm -rf "$TMP"' EXIT

# The libraries of the commands that are not PDDL: FFmpeg (libavcodec and the codecs it
# brings), GL / EGL / GLFW / epoxy, the editor's, and the geometry's (OMPL and boost, FCL,
# assimp, yaml-cpp, urdfdom).
graphics='lib(avcodec|avformat|avutil|swscale|EGL|GL|GLX|glfw|epoxy|X11)\.so'
geometry='lib(ompl|boost_[a-z_]*|fcl|ccd|octomap|assimp|yaml-cpp|urdfdom_[a-z]*)\.so'

# loaded LOG ARGS...: runs asymov ARGS... with the loader's log of the files it opens in LOG
# (LD_DEBUG=files; the log of an exec'ed binary is appended to the same file), stdout and
# stderr in LOG.out; returns asymov's exit status.
loaded() {
  local log=$1
  shift
  LD_DEBUG=files LD_DEBUG_OUTPUT="$log" "$asymov" "$@" >"$log.out" 2>&1
  local rc=$?
  cat "$log".[0-9]* >"$log.all" 2>/dev/null
  # The check is worth something only if the log shows the libraries that are loaded.
  grep -q 'file=libstdc++\.so' "$log.all" || die "no loader log for asymov $* (LD_DEBUG ignored?)"
  return $rc
}

# none LOG RE WHAT: LOG names no library matching RE.
none() {
  if grep -E "file=$2" "$1.all" | grep -q .; then
    grep -E "file=$2" "$1.all" | sed 's/^ *[0-9]*: *//' | sort -u | head -n 10 >&2
    die "$3 loads the libraries above"
  fi
}

case $case_name in
  pddl_libraries)
    loaded "$TMP/plan" pddl-plan gripper/domain.pddl gripper/p01.pddl ||
      die "pddl-plan failed: $(cat "$TMP/plan.out")"
    grep -q '^; cost = 5 (plan length)$' "$TMP/plan.out" || die "pddl-plan: $(cat "$TMP/plan.out")"
    none "$TMP/plan" "$graphics" "pddl-plan"
    none "$TMP/plan" "$geometry" "pddl-plan"
    loaded "$TMP/val" validate gripper/domain.pddl gripper/p01.pddl plans/gripper-p01-valid.plan ||
      die "validate failed: $(cat "$TMP/val.out")"
    none "$TMP/val" "$graphics" "validate DOMAIN PROBLEM PLAN"
    none "$TMP/val" "$geometry" "validate DOMAIN PROBLEM PLAN"
    loaded "$TMP/ver" --version || die "--version failed"
    none "$TMP/ver" "$graphics|$geometry" "--version"
    echo "pddl-plan, validate and --version load none of the graphics or geometry libraries"
    ;;
  geometry_libraries)
    loaded "$TMP/check" check hybrid/lanes/scenario.yaml || die "check failed: $(cat "$TMP/check.out")"
    grep -q 'file=libfcl\.so' "$TMP/check.all" || die "check did not load FCL (not handed on?)"
    none "$TMP/check" "$graphics" "check"
    echo "check loads FCL and none of the graphics libraries"
    ;;
  ui_libraries)
    loaded "$TMP/render" render --help || die "render --help failed: $(cat "$TMP/render.out")"
    grep -q 'file=libavcodec\.so' "$TMP/render.all" || die "render did not load FFmpeg (not handed on?)"
    grep -q -- '--size' "$TMP/render.out" || die "render --help: $(cat "$TMP/render.out")"
    echo "render --help runs in asymov-ui"
    ;;
  missing_face)
    cp "$asymov" "$TMP/asymov" || die "cannot copy $asymov"
    help_alone=$("$TMP/asymov" --help) || die "--help without the other binaries failed"
    [ "$help_alone" = "$("$asymov" --help)" ] || die "--help differs without the other binaries"
    "$TMP/asymov" pddl-plan gripper/domain.pddl gripper/p01.pddl >"$TMP/out" 2>&1 ||
      die "pddl-plan without the other binaries failed: $(cat "$TMP/out")"
    "$TMP/asymov" check hybrid/lanes/scenario.yaml >"$TMP/out" 2>&1
    rc=$?
    [ "$rc" -eq 40 ] || die "check without asymov-geometry exited $rc, expected 40: $(cat "$TMP/out")"
    grep -q '^asymov: check is run by asymov-geometry, which cannot be started (.*): the installation is incomplete$' \
      "$TMP/out" || die "check without asymov-geometry: $(cat "$TMP/out")"
    [ -s "$TMP/out" ] && [ "$(wc -l <"$TMP/out")" -eq 1 ] || die "more than the error: $(cat "$TMP/out")"
    echo "without the other binaries: help and pddl-plan work, check: $(cat "$TMP/out")"
    ;;
  *) die "unknown case $case_name" ;;
esac
