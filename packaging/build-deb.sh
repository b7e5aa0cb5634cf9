#!/usr/bin/env bash
# Builds the Debian package (CPack DEB) and prints its absolute path as the only line on stdout
# (the build's own output goes to stderr). Used by test-deb.sh and test-deb-fresh.sh.
#
#   bash packaging/build-deb.sh [BUILD_DIR]      # default build/package (release, no tests)
#
# BUILD_DIR is configured from the release preset with tests and benchmarks off when it does
# not exist yet: cpack builds every target of its folder, and build/release's are hundreds.
# Any BUILD_DIR already configured (build/release included) is used as it is.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/package}
{
  if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake --preset release -B "$build" -DASYMOV_BUILD_TESTS=OFF -DASYMOV_BUILD_BENCH=OFF
  fi
  cmake --build "$build" --target asymov asymov_man
  rm -f "$build"/asymov-studio_*.deb
  (cd "$build" && cpack -G DEB)
} >&2
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
deb=$(ls "$build"/asymov-studio_"$version"_*.deb)
echo "$(cd "$(dirname "$deb")" && pwd)/$(basename "$deb")"
