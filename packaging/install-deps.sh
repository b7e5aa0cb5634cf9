#!/usr/bin/env bash
# Installs every Debian 12 package aSyMov Studio builds, tests or runs with.
# Idempotent: apt-get skips what is already installed. Works as root without sudo
# (a minimal Debian 12 has neither sudo nor package lists), or via sudo when not root.
#
#   bash packaging/install-deps.sh          # build + runtime + test packages
#
# Later parts of the product add their libraries here, never elsewhere.
set -euo pipefail

if [ "$(id -u)" -eq 0 ]; then
  SUDO=""
elif command -v sudo >/dev/null 2>&1; then
  SUDO="sudo"
else
  echo "install-deps.sh: run as root (or install sudo)" >&2
  exit 1
fi

PACKAGES=(
  # toolchain and build
  build-essential cmake ninja-build ccache pkg-config git clang-format
  # command line, formatting, data files
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libfmt-dev
  # geometry: linear algebra, meshes, robot descriptions, collision
  libeigen3-dev libassimp-dev liburdfdom-dev liburdfdom-headers-dev libfcl-dev libccd-dev
  # motion planning (OMPL needs these Boost parts beside it)
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  # tests and benchmarks; clang + its runtimes for the libFuzzer targets (tests/fuzz: libFuzzer
  # and the sanitizer runtimes are in libclang-rt-14-dev, only a Recommends of clang)
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
  # renderer (ui/render): GL through libepoxy, EGL headless on Mesa (llvmpipe without a GPU),
  # GLFW windows, Dear ImGui (its OpenGL3 backend loads libGL.so.1 even under EGL), stb (PNG,
  # the label font); video (ui/video): libavcodec/libavformat/libswscale (libx264 comes with them)
  libepoxy-dev libegl-dev libgl1 libegl-mesa0 libgl1-mesa-dri libglfw3-dev libimgui-dev libstb-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  # tests of the editor's window mode (GLFW on GLX) on a virtual X server: xvfb-run needs xauth
  xvfb xauth
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps.sh: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
