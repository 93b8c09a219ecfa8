#!/usr/bin/env bash
# Configures and builds mien (Release, all cores) into build/ (or $MIEN_BUILD_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MIEN_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMIEN_BUILD_TESTS=ON \
  -DMIEN_BUILD_BENCHMARKS=ON "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
