#!/usr/bin/env bash
# Configures and builds mien (Release, all cores) into build/ (or $MIEN_BUILD_DIR).
# Unity build (CMake batches of 16 sources per compiler run): a build from a clean checkout takes
# half the time; linked by lld where it is installed. While editing, pass -DCMAKE_UNITY_BUILD=OFF for one-file rebuilds (which also shows a
# source that misses an include of its own: in a batch, an earlier source's includes hide it).
# usage: scripts/build.sh [CMAKE-OPTION...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MIEN_BUILD_DIR:-$root/build}
linker=()
command -v ld.lld >/dev/null &&
  linker=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=lld
    -DCMAKE_MODULE_LINKER_FLAGS=-fuse-ld=lld)
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMIEN_BUILD_TESTS=ON \
  -DMIEN_BUILD_BENCHMARKS=ON -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16 \
  "${linker[@]}" "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
