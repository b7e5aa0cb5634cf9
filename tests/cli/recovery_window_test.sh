#!/usr/bin/env bash
# The editor's crash recovery in a real window (GLFW on GLX, Mesa) on a virtual X server:
#   1. `asymov edit` in the window on a copy of a scenario moves an object (--do runs in the
#      window too, which then stays open) and keeps running until its recovery file
#      (<settings folder>/recovery/<hash>.json) names the edited object;
#   2. the editor is killed hard (SIGKILL: no destructor, no normal quit);
#   3. a second window session on the same world recovers the edit at load, saves it (the
#      world file gets the moved pose) and quits normally, which removes the recovery file.
# The unit tests (tests/unit/test_recovery.cpp) cover the file's format, text tabs and errors.
#
#   recovery_window_test.sh ASYMOV SCENARIO_DIR XVFB_RUN
set -u
asymov=$1 src=$2 xvfb_run=$3
t=$(mktemp -d "${TMPDIR:-/tmp}/asymov-recovery-window.XXXXXX") || exit 2
runner=
cleanup() {
  if [ -s "$t/pid" ]; then kill -KILL "$(cat "$t/pid")" 2>/dev/null; fi
  if [ -n "$runner" ]; then wait "$runner" 2>/dev/null; fi
  rm -rf "$t"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$t"/first.log "$t"/second.log; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done
  exit 1
}
mkdir "$t/sc"
cp "$src"/*.yaml "$src"/*.pddl "$t/sc/"
edit=(edit "$t/sc/scenario.yaml" --settings "$t/settings.json" --size 640x360 --seed 1)

# 1. The window session that will die. The wrapper shell records the editor's own pid.
"$xvfb_run" -a -s "-screen 0 1024x768x24" bash -c 'echo $$ > "$0"; exec "$@"' "$t/pid" \
  "$asymov" "${edit[@]}" --do "move-object flat-box 4 2 0.6" >"$t/first.log" 2>&1 &
runner=$!
rec=
for _ in $(seq 1 600); do # up to 60 s (the load; the file follows within half a second)
  rec=$(ls "$t"/recovery/*.json 2>/dev/null | head -n 1)
  if [ -n "$rec" ] && grep -q flat-box "$rec"; then break; fi
  rec=
  kill -0 "$runner" 2>/dev/null || fail "the editor ended before writing its recovery file"
  sleep 0.1
done
[ -n "$rec" ] || fail "no recovery file naming flat-box within 60 s"
echo "recovery file: $rec ($(stat -c %s "$rec") bytes)"

# 2. Killed hard.
pid=$(cat "$t/pid")
kill -KILL "$pid" || fail "could not kill the editor ($pid)"
wait "$runner"
rc=$?
runner=
rm -f "$t/pid"
echo "editor $pid killed (xvfb-run exit $rc)"
[ -f "$rec" ] || fail "the recovery file is gone after SIGKILL"
grep -q 'flat-box' "$t/sc/world.yaml" || fail "world.yaml lost flat-box"
before=$(cksum <"$t/sc/world.yaml")

# 3. The next window session on that world recovers the edit; save and quit.
"$xvfb_run" -a -s "-screen 0 1024x768x24" "$asymov" "${edit[@]}" --do "save; quit" \
  >"$t/second.log" 2>&1
rc=$?
cat "$t/second.log"
[ "$rc" = 0 ] || fail "the second session exited $rc"
grep -q 'recovered the unsaved work of a session that did not quit normally (1 edited bodies' \
  "$t/second.log" || fail "the second session did not report the recovery"
[ "$(cksum <"$t/sc/world.yaml")" != "$before" ] || fail "the recovered edit was not saved"
# The saved pose of flat-box: x 4, y 2 (was 2.5), z 0.6.
awk '/name: flat-box/ { on = 1 } on && /pose:/ { print; exit }' "$t/sc/world.yaml" | tee "$t/pose"
grep -Eq 'xyz: \[4(\.0+)?, 2(\.0+)?, 0\.60*\]' "$t/pose" || fail "flat-box's saved pose is not [4, 2, 0.6]"
[ -z "$(ls "$t"/recovery/ 2>/dev/null)" ] || fail "recovery files left after a normal quit: $(ls "$t"/recovery/)"
echo PASS
