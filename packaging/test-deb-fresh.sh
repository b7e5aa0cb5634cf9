#!/usr/bin/env bash
# The Debian package on a fresh machine: builds the .deb, bootstraps a minimal Debian 12
# (bookworm, debootstrap --variant=minbase: apt and 88 essential packages, no GL, no X, no
# ffmpeg) in a folder, installs the package there with `apt-get install ./asymov-studio_*.deb`
# (so apt resolves every declared Depends from nothing; --no-install-recommends, so that
# Recommends cannot hide a missing Depends), and runs the installed program's headless main
# job (packaging/run.sh's: plan, validate, export-video, the editor's screenshot) from the
# installed location inside that root, as root, with a clean environment (no DISPLAY).
#
#   bash packaging/test-deb-fresh.sh [BUILD_DIR]     # default build/package, as build-deb.sh
#
# Needs root (debootstrap, chroot, mounts; sudo is not used) and the Debian mirror the host's
# apt uses (read from /etc/apt/sources.list and /etc/apt/sources.list.d/*). It changes
# nothing on the host but ROOT: not part of CI (packaging/test.sh); about 4-5 minutes on
# 2 cores once the package is built (README "Packaging").
#
# Idempotent: each run starts from a pristine root. The first run bootstraps it and keeps a
# tarball of it (ROOT.base.tar); later runs unpack that instead (debootstrap again with
# ASYMOV_FRESH_REBOOTSTRAP=1). /proc, /sys, /dev and /dev/pts are bind-mounted into the root
# while it runs and unmounted on exit, also on failure or Ctrl-C; a root left mounted by a
# killed run is unmounted first. The root is deleted at the end unless ASYMOV_FRESH_KEEP=1.
#
#   ASYMOV_FRESH_ROOT      the root folder (default /tmp/asymov-fresh-root)
#   ASYMOV_FRESH_MIRROR    the Debian mirror (default: the host's, else deb.debian.org)
#   ASYMOV_FRESH_KEEP=1    keep the root (with the package installed) afterwards
#   ASYMOV_FRESH_REBOOTSTRAP=1   debootstrap again instead of reusing ROOT.base.tar
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/package}
root=${ASYMOV_FRESH_ROOT:-/tmp/asymov-fresh-root}
base_tar=$root.base.tar
logs=$root.logs  # debootstrap and apt logs, the job's outputs: kept, overwritten by the next run
suite=bookworm

fail() {
  echo "test-deb-fresh.sh: FAIL: $*" >&2
  exit 1
}
step() { printf '\n== %s\n' "$*"; }
[ "$(id -u)" -eq 0 ] || fail "run as root: debootstrap, chroot and mount need it"
case $root in
  /tmp/?* | /var/tmp/?* | /work/?*) ;;
  *) fail "ASYMOV_FRESH_ROOT=$root: refusing a root outside /tmp, /var/tmp or /work" ;;
esac
command -v debootstrap >/dev/null 2>&1 || fail "debootstrap not found (apt-get install debootstrap)"
t_start=$(date +%s)

# -- mounts --------------------------------------------------------------------------------
mounts_under() { awk -v r="$root" '$2 == r || index($2, r "/") == 1 { print $2 }' /proc/mounts; }
unmount_all() {
  local m
  # Deepest first (dev/pts before dev).
  for m in $(mounts_under | sort -r); do
    umount "$m" 2>/dev/null || umount -l "$m"
  done
  if [ -n "$(mounts_under)" ]; then
    echo "test-deb-fresh.sh: still mounted under $root: $(mounts_under | tr '\n' ' ')" >&2
    return 1
  fi
}
# Never delete through a mount point: rm -rf of a root with /dev bound in would empty /dev.
remove_root() {
  unmount_all || fail "not removing $root: something is still mounted there"
  rm -rf --one-file-system "$root"
}
cleanup() {
  local rc=$?
  unmount_all || rc=1
  if [ -z "${ASYMOV_FRESH_KEEP:-}" ] && [ -d "$root" ]; then
    rm -rf --one-file-system "$root"
    echo "test-deb-fresh.sh: removed $root (kept: $base_tar)"
  elif [ -d "$root" ]; then
    echo "test-deb-fresh.sh: kept $root (ASYMOV_FRESH_KEEP)"
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# -- the package ---------------------------------------------------------------------------
step "build ($build) and package"
deb=$(bash packaging/build-deb.sh "$build")
version=$(dpkg-deb -f "$deb" Version)
echo "package: $deb ($(stat -c %s "$deb") bytes)"
echo "Depends: $(dpkg-deb -f "$deb" Depends)"

# -- the mirror: the host's Debian sources for this suite ----------------------------------
# "URI SUITE" pairs from one-line .list files and deb822 .sources files.
host_sources() {
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    sed -e 's/\[[^]]*\]//' "$f" | awk '$1 == "deb" { print $2, $3 }'
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk 'function flush() { if (t ~ /(^| )deb( |$)/) for (i in u) for (j in s) print u[i], s[j];
                            delete u; delete s; t = "" }
         /^[ \t]*$/ { flush(); next } /^#/ { next }
         tolower($1) == "types:" { t = " " substr($0, index($0, ":") + 1) " " }
         tolower($1) == "uris:" { for (k = 2; k <= NF; k++) u[k] = $k }
         tolower($1) == "suites:" { for (k = 2; k <= NF; k++) s[k] = $k }
         END { flush() }' "$f"
  done
}
sources=$(host_sources | awk -v s="$suite" '$2 == s || $2 == s "-updates" || $2 == s "-security"' |
  sort -u)
mirror=${ASYMOV_FRESH_MIRROR:-$(awk -v s="$suite" '$2 == s { print $1; exit }' <<<"$sources")}
mirror=${mirror:-http://deb.debian.org/debian}
[ -n "$sources" ] || sources="$mirror $suite"
step "sources of the fresh root (from the host's apt configuration)"
printf '%s\n' "$sources" | sed 's/^/deb /; s/$/ main/' | tee /tmp/asymov-fresh-sources.$$
echo "debootstrap mirror: $mirror"

# -- a pristine root -----------------------------------------------------------------------
step "a pristine Debian 12 root in $root"
remove_root
rm -rf "$logs"
mkdir -p "$logs"
if [ -n "${ASYMOV_FRESH_REBOOTSTRAP:-}" ] || [ ! -s "$base_tar" ]; then
  t0=$(date +%s)
  debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$logs/debootstrap.log" 2>&1 ||
    { tail -n 20 "$logs/debootstrap.log"; fail "debootstrap failed (log: $logs/debootstrap.log)"; }
  echo "debootstrap --variant=minbase $suite: $(($(date +%s) - t0)) s"
  tar -C "$root" -cf "$base_tar.tmp" . && mv "$base_tar.tmp" "$base_tar"
else
  mkdir -p "$root"
  tar -C "$root" -xf "$base_tar"
  echo "unpacked $base_tar (made by an earlier run; ASYMOV_FRESH_REBOOTSTRAP=1 to redo it)"
fi
mv /tmp/asymov-fresh-sources.$$ "$root/etc/apt/sources.list"
rm -f "$root"/etc/apt/sources.list.d/*
cp -L /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
mount -t proc proc "$root/proc"
mount --bind /sys "$root/sys"
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"
in_root() { chroot "$root" env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 \
  DEBIAN_FRONTEND=noninteractive "$@"; }
# Installed size: without apt's package lists and downloaded archives.
root_kb() {
  du -sk --one-file-system --exclude=./var/lib/apt/lists --exclude=./var/cache/apt "$root/." |
    cut -f1
}
npkg0=$(in_root dpkg-query -W -f='${Status}\n' | grep -c 'install ok installed')
kb0=$(root_kb)
echo "$npkg0 packages installed, $((kb0 / 1024)) MiB"
if in_root sh -c 'command -v asymov' >/dev/null 2>&1; then fail "asymov is already in the fresh root"; fi

# -- install the package: apt resolves its Depends from nothing ----------------------------
step "apt-get update"
t0=$(date +%s)
in_root apt-get update -qq
t_update=$(($(date +%s) - t0))
cp "$deb" "$root/tmp/"
step "apt-get install --no-install-recommends ./$(basename "$deb")"
t0=$(date +%s)
in_root sh -c "cd /tmp && apt-get install -y --no-install-recommends ./$(basename "$deb")" \
  >"$logs/install.log" 2>&1 || { tail -n 30 "$logs/install.log"; fail "apt-get install failed"; }
t_install=$(($(date +%s) - t0))
grep -E '^(Need to get|After this operation)|newly installed' "$logs/install.log" | tee "$logs/summary"
npkg1=$(in_root dpkg-query -W -f='${Status}\n' | grep -c 'install ok installed')
kb1=$(root_kb)
in_root dpkg-query -W -f='${Package}\n' | sort >"$logs/packages"
in_root dpkg-query -W -f='${Package} ${Version} ${Status}\n' asymov-studio
for b in /usr/bin/asymov /usr/libexec/asymov-studio/asymov-geometry \
  /usr/libexec/asymov-studio/asymov-ui; do
  missing=$(in_root ldd "$b" | grep 'not found' || true)
  [ -z "$missing" ] || fail "unresolved libraries of $b in the fresh root: $missing"
done

# -- the main job, from the installed location ---------------------------------------------
# As root in a clean environment: no DISPLAY, no ASYMOV_DATA_DIR, cwd a scratch folder.
sc=/usr/share/asymov-studio/assets/scenarios/forklifts-blocked/scenario.yaml
job() { in_root sh -c "mkdir -p /tmp/job && cd /tmp/job && $*"; }
step "asymov --version; asymov (headless: the hint names the installed default scenario)"
job "asymov --version" | tee "$logs/version"
[ "$(head -n 1 "$logs/version")" = "asymov $version" ] || fail "--version: $(head -n 1 "$logs/version")"
job "asymov" | tee "$logs/hint" || true
grep -q "$sc" "$logs/hint" || fail "the headless hint does not name $sc"
t0=$(date +%s)
step "asymov check"
job "asymov check $sc"
step "asymov plan (the hybrid planner)"
job "asymov plan $sc --json forklifts-blocked.plan.json --trace forklifts-blocked.trace.jsonl" |
  tail -n 4
step "asymov validate"
job "asymov validate $sc forklifts-blocked.plan.json"
step "asymov export-video (EGL headless on Mesa llvmpipe, H.264)"
job "asymov export-video $sc --plan forklifts-blocked.plan.json -o forklifts-blocked.mp4 --no-progress"
[ "$(head -c 8 "$root/tmp/job/forklifts-blocked.mp4" | tail -c 4)" = ftyp ] ||
  fail "forklifts-blocked.mp4 is no MP4 file"
echo "forklifts-blocked.mp4: $(stat -c %s "$root/tmp/job/forklifts-blocked.mp4") bytes"
step "asymov edit --headless (the editor on EGL, plan scrubbed to 60 s, screenshot)"
job "asymov edit $sc --headless --size 1280x720 --do 'run; scrub 60' --screenshot forklifts-blocked-editor.png"
[ "$(head -c 4 "$root/tmp/job/forklifts-blocked-editor.png" | tail -c 3)" = PNG ] ||
  fail "no editor screenshot"
t_job=$(($(date +%s) - t0))
ls -l "$root/tmp/job"
cp -r "$root/tmp/job" "$logs/"

# -- as an unprivileged user (files readable, nothing written beside the program) ----------
step "as nobody: asymov check, plan, validate, edit --headless"
chroot --userspec=65534:65534 "$root" env -i HOME=/tmp/nobody PATH=/usr/bin:/bin LANG=C.UTF-8 \
  sh -c "mkdir -p /tmp/nobody && cd /tmp/nobody && asymov check $sc >/dev/null &&
    asymov plan $sc --json p.json | tail -n 1 && asymov validate $sc p.json &&
    asymov edit $sc --headless --size 320x180 --screenshot e.png" ||
  fail "the installed program does not run as an unprivileged user"

# -- the window mode (the desktop entry's job) on a virtual X server -----------------------
# xvfb is a test tool, not a dependency: it is installed after the package's closure was
# recorded, and every library the editor loads in its window must come from that closure.
step "the editor's window on Xvfb (GLFW, GLX on Mesa), libraries from the package's closure"
t0=$(date +%s)
in_root apt-get install -y -qq --no-install-recommends xvfb xauth >"$logs/xvfb-install.log" 2>&1 ||
  { tail -n 20 "$logs/xvfb-install.log"; fail "apt-get install xvfb failed"; }
in_root sh -c "cd /tmp/job && xvfb-run -a -s '-screen 0 1024x768x24' env LD_DEBUG=files \
  LD_DEBUG_OUTPUT=/tmp/job/ld asymov edit $sc --size 640x360 --seed 1 --measure-frames 30" ||
  fail "the editor's window mode failed"
libs=$(sed -n 's/.*calling init: \(.*\)$/\1/p' "$root"/tmp/job/ld.* | sort -u)
printf '%s\n' "$libs" >"$logs/window-libraries"
nlibs=0
outside=()
for l in $libs; do
  case $l in /usr/bin/asymov | /usr/libexec/asymov-studio/*) continue ;; esac
  r=$(in_root readlink -f "$l")
  pkg=$(in_root dpkg -S "$r" 2>/dev/null || in_root dpkg -S "${r#/usr}" 2>/dev/null || true)
  pkg=${pkg%%:*}
  pkg=${pkg%%,*}
  [ -n "$pkg" ] || fail "$l (loaded by the editor's window) belongs to no package"
  grep -qx "$pkg" "$logs/packages" || outside+=("$l ($pkg)")
  nlibs=$((nlibs + 1))
done
[ "${#outside[@]}" -eq 0 ] ||
  fail "the window loaded libraries of packages that the Depends do not bring in: ${outside[*]}"
echo "the $nlibs libraries the window loaded all come from the package's dependencies" \
  "($(($(date +%s) - t0)) s with the Xvfb install)"

step "test-deb-fresh.sh: OK"
echo "package:   $(basename "$deb"), $(stat -c %s "$deb") bytes"
echo "fresh root: $npkg0 packages, $((kb0 / 1024)) MiB -> $npkg1 packages, $((kb1 / 1024)) MiB" \
  "(+$((npkg1 - npkg0)) packages, +$(((kb1 - kb0) / 1024)) MiB)"
sed 's/^/apt: /' "$logs/summary"
echo "times:     apt-get update ${t_update} s, apt-get install ${t_install} s," \
  "main job ${t_job} s, whole run $(($(date +%s) - t_start)) s"
