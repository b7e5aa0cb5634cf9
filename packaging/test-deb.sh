#!/usr/bin/env bash
# Builds the Debian package, inspects it, installs it with apt (so that its declared
# dependencies are resolved), runs the installed program's main job headless from a folder
# outside the source tree, then removes the package. Needs root (or sudo) and apt; it changes
# the machine's installed packages, so it is not part of CI (packaging/test.sh): run it by hand.
#
#   bash packaging/test-deb.sh [BUILD_DIR]      # default build/package (release, no tests)
#
# BUILD_DIR: see build-deb.sh (default build/package, configured without tests when new).
# test-deb-fresh.sh installs the same package into a freshly bootstrapped Debian 12 instead.
# Set ASYMOV_KEEP_PACKAGE=1 to leave the package installed afterwards.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
build=${1:-build/package}

if [ "$(id -u)" -eq 0 ]; then
  SUDO=""
elif command -v sudo >/dev/null 2>&1; then
  SUDO="sudo"
else
  echo "test-deb.sh: run as root (or install sudo): it installs the package" >&2
  exit 1
fi

fail() {
  echo "test-deb.sh: FAIL: $*" >&2
  exit 1
}
step() { printf '\n== %s\n' "$*"; }

# -- build ---------------------------------------------------------------------------------
step "build ($build) and package"
deb=$(bash packaging/build-deb.sh "$build")
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
echo "package: $deb ($(du -h "$deb" | cut -f1), $(stat -c %s "$deb") bytes)"

# -- inspect -------------------------------------------------------------------------------
step "dpkg-deb -I"
dpkg-deb -I "$deb"
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = asymov-studio ] || fail "package name is '$(field Package)'"
[ "$(field Version)" = "$version" ] || fail "version '$(field Version)' is not $version"
[ "$(field Section)" = science ] || fail "section is '$(field Section)'"
depends=$(field Depends)
echo "Depends: $depends"
# Those that dpkg-shlibdeps finds (linked), and those the program loads at run time.
for p in libc6 libstdc++6 libompl16 libfcl0.7 libassimp5 libavcodec59 libavformat59 \
  libswscale6 libepoxy0 libglfw3 libyaml-cpp0.7 libgl1 libegl1 libegl-mesa0 libgl1-mesa-dri \
  libxrandr2 libxinerama1 libxcursor1 libxi6; do
  tr ',' '\n' <<<"$depends" | awk '{ print $1 }' | grep -qxF "$p" || fail "Depends lacks $p"
done

step "dpkg-deb -c"
contents=$(dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|')
printf '%s\n' "$contents" | grep -v '/$' | grep -v '^/usr/share/asymov-studio/assets/.*/.*/' || true
for f in /usr/bin/asymov \
  /usr/libexec/asymov-studio/asymov-geometry \
  /usr/libexec/asymov-studio/asymov-ui \
  /usr/share/asymov-studio/assets/README.md \
  /usr/share/asymov-studio/assets/scenarios/forklifts-blocked/scenario.yaml \
  /usr/share/asymov-studio/assets/pddl/forklifts/domain.pddl \
  /usr/share/applications/asymov-studio.desktop \
  /usr/share/icons/hicolor/scalable/apps/asymov-studio.svg \
  /usr/share/man/man1/asymov.1.gz \
  /usr/share/bash-completion/completions/asymov \
  /usr/share/doc/asymov-studio/copyright; do
  grep -qx "$f" <<<"$contents" || fail "the package lacks $f"
done
# Every asset file of the source tree is in the package; no shader files (they are embedded).
while IFS= read -r f; do
  grep -qx "/usr/share/asymov-studio/$f" <<<"$contents" || fail "the package lacks $f"
done < <(git ls-files assets 2>/dev/null || (find assets -type f | sort))
if grep -Eq '\.(vert|frag|glsl)$' <<<"$contents"; then fail "shader sources installed"; fi

# The completion knows every subcommand and option of the CLI (the built binary's --help).
step "bash completion against --help"
bin=$build/app/asymov
completion=packaging/asymov.bash-completion
subs=$("$bin" --help | awk '/^Subcommands:/ { on = 1; next } on && /^$/ { on = 0 } on && /^  [^ ]/ { print $1 }')
for s in $subs; do
  grep -q -- "$s" "$completion" || fail "$completion lacks the subcommand $s"
  for o in $("$bin" "$s" --help | grep -oE '^  (-[a-zA-Z],)?--?[a-zA-Z][-a-zA-Z0-9]*' | tr ',' ' '); do
    grep -q -- "$o\b" "$completion" || fail "$completion lacks $s $o"
  done
done
echo "completion lists all $(wc -w <<<"$subs") subcommands and their options"

# -- install -------------------------------------------------------------------------------
step "apt-get install $deb"

if dpkg-query -W -f='${Status}' asymov-studio 2>/dev/null | grep -q "install ok installed"; then

  echo "(asymov-studio was already installed: reinstalling it)"
fi
cleanup() {
  if [ -z "${ASYMOV_KEEP_PACKAGE:-}" ] && [ -n "${installed_now:-}" ]; then
    step "apt-get remove asymov-studio"
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get remove -y -qq --purge asymov-studio
    [ ! -e /usr/bin/asymov ] || echo "test-deb.sh: /usr/bin/asymov still there after removal" >&2
  fi
}
trap cleanup EXIT
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y --reinstall --no-install-recommends "$deb"
installed_now=1
dpkg-query -W -f='${Package} ${Version} ${Status}\n' asymov-studio
# asymov and the two binaries it hands commands to (app/face.hpp).
bins="/usr/bin/asymov /usr/libexec/asymov-studio/asymov-geometry /usr/libexec/asymov-studio/asymov-ui"
for b in $bins; do
  [ -x "$b" ] || fail "$b not installed"
  missing=$(ldd "$b" | grep 'not found' || true)
  [ -z "$missing" ] || fail "unresolved libraries of $b: $missing"
done

# -- run the installed program, away from the source tree ----------------------------------
work=$(mktemp -d /tmp/asymov-deb-test.XXXXXX)
cd "$work"
sc=/usr/share/asymov-studio/assets/scenarios/forklifts-blocked/scenario.yaml

step "asymov --version"
/usr/bin/asymov --version | tee version.txt
[ "$(head -n 1 version.txt)" = "asymov $version" ] || fail "--version says '$(head -n 1 version.txt)'"

step "asymov (no subcommand, headless: the hint names the installed default scenario)"
env -u DISPLAY -u WAYLAND_DISPLAY /usr/bin/asymov | tee default.txt
grep -q "$sc" default.txt || fail "the default scenario is not found at $sc"

step "asymov check"
/usr/bin/asymov check "$sc"

step "asymov plan"
/usr/bin/asymov plan "$sc" --json plan.json --trace trace.jsonl | tail -n 3
[ -s plan.json ] || fail "no plan.json"

step "asymov validate"
/usr/bin/asymov validate "$sc" plan.json

step "asymov export-video (the headless main job), with the libraries it loads"
LD_DEBUG=files LD_DEBUG_OUTPUT="$work/ld" /usr/bin/asymov export-video "$sc" --plan plan.json \
  -o "$work/x.mp4" --size 320x180 --fps 10 --speed 10 --no-progress
[ "$(head -c 8 x.mp4 | tail -c 4)" = ftyp ] || fail "x.mp4 is no MP4 file"
echo "x.mp4: $(stat -c %s x.mp4) bytes"
# Every library the run loaded (linked or dlopen'ed: libGL, libEGL, Mesa's llvmpipe) belongs
# to a package that the package's dependencies bring in.
closure=$(apt-cache depends --recurse --installed --no-recommends --no-suggests --no-conflicts \
  --no-breaks --no-replaces --no-enhances asymov-studio 2>/dev/null | grep -v '^ ' | sed 's/:.*$//' |
  sort -u)
libs=$(sed -n 's/.*calling init: \(.*\)$/\1/p' "$work"/ld.* | sort -u)
nlibs=0
for l in $libs; do
  case $l in /usr/bin/asymov | /usr/libexec/asymov-studio/*) continue ;; esac
  r=$(readlink -f "$l")
  pkg=$(dpkg -S "$r" 2>/dev/null || dpkg -S "${r#/usr}" 2>/dev/null || dpkg -S "/usr$r" 2>/dev/null || true)
  pkg=${pkg%%:*}
  pkg=${pkg%%,*}
  [ -n "$pkg" ] || fail "$l (loaded by export-video) belongs to no package"
  grep -qx "$pkg" <<<"$closure" || fail "$l is in $pkg, which asymov-studio's Depends do not bring in"
  nlibs=$((nlibs + 1))
done
echo "the $nlibs libraries loaded all come from the dependencies"

step "asymov edit --headless (the editor, scripted, with a screenshot)"
/usr/bin/asymov edit "$sc" --headless --size 320x180 --do "run; scrub 60" --screenshot editor.png
[ -s editor.png ] || fail "no editor.png"

step "man -w asymov, the desktop entry, the completion"
man -w asymov
man -w asymov | grep -q '^/usr/share/man/man1/asymov.1.gz$' || fail "man does not find asymov(1)"
MANWIDTH=80 man asymov 2>/dev/null | sed -n '1,12p'
if command -v desktop-file-validate >/dev/null 2>&1; then
  desktop-file-validate /usr/share/applications/asymov-studio.desktop
fi
grep -q '^Exec=asymov' /usr/share/applications/asymov-studio.desktop || fail "desktop entry Exec"
bash -c 'source /usr/share/bash-completion/completions/asymov && complete -p asymov'

# No path of the source or build tree in the installed program.
for b in $bins; do
  if strings "$b" | grep -F "$repo/" | grep -q .; then
    strings "$b" | grep -F "$repo/" | head -n 5
    fail "the installed $b names paths under $repo"
  fi
done

cd /
rm -rf "$work"
step "test-deb.sh: OK ($deb)"
