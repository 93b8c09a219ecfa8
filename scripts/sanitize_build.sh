#!/usr/bin/env bash
# Configures and builds the sanitizer tree build-asan/ (or $MIEN_SANITIZE_BUILD_DIR), which both
# scripts/test.sh --sanitize (the unit and cli tests under AddressSanitizer and UBSan) and
# scripts/fuzz.sh (the libFuzzer harnesses) use: with clang the libraries are compiled once, with
# -fsanitize=fuzzer-no-link,address,undefined (MIEN_FUZZ), and the tests, tools and harnesses link
# them. Without clang, gcc builds it with MIEN_SANITIZE and there are no harnesses.
# The real-data tests are left out unless MIEN_SANITIZE_DATA_TESTS=ON (scripts/test.sh --sanitize
# --all).
# usage: scripts/sanitize_build.sh [TARGET...]   (no target: everything)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MIEN_SANITIZE_BUILD_DIR:-$root/build-asan}
# -O1 with line tables only: what the sanitizers' documentation suggests for usable stack traces,
# and a third less compile time than RelWithDebInfo's -O2 -g. A unity build as in build/ (batches
# of 8 sources): on 2 cores it builds in 4.8 min instead of about 8, which keeps CI under its 15
# minutes; a source that misses an include of its own is then found by a one-file build
# (-DCMAKE_UNITY_BUILD=OFF), not here.
if command -v clang++ >/dev/null; then
  compiler=clang++ cc=clang flags=(-DMIEN_FUZZ=ON) debug=-gline-tables-only
else
  compiler=g++ cc=gcc flags=(-DMIEN_SANITIZE=ON) debug=-g1
fi
# lld links the static, instrumented programs (400 MB of them) in a fraction of ld's time.
linker=()
command -v ld.lld >/dev/null && linker=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld)
# A tree configured with the other compiler cannot be switched: it is made anew.
if [ -f "$build/CMakeCache.txt" ] && ! grep -q "^CMAKE_CXX_COMPILER:.*$compiler\$" "$build/CMakeCache.txt"; then
  rm -rf "$build"
fi
CXX=$compiler CC=$cc cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 $debug -DNDEBUG" -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16 -DBUILD_SHARED_LIBS=OFF "${linker[@]}" \
  -DMIEN_BUILD_TESTS=ON -DMIEN_BUILD_DATA_TESTS="${MIEN_SANITIZE_DATA_TESTS:-OFF}" -DMIEN_BUILD_TOOLS=ON \
  -DMIEN_BUILD_BENCHMARKS=OFF "${flags[@]}" >/dev/null
if [ $# -gt 0 ]; then
  cmake --build "$build" -j "$(nproc)" --target "$@" >/dev/null
else
  cmake --build "$build" -j "$(nproc)"
fi
