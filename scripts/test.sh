#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole ctest suite.
# Set MIEN_DATA to ../shared/data (or another copy) to run the real-data tests too.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# The browser only matters to the data tests (it renders the experiments' report).
if [ -n "${MIEN_DATA:-}" ]; then "$root/scripts/setup.sh" --with-browser; else "$root/scripts/setup.sh"; fi
"$root/scripts/build.sh"
build=${MIEN_BUILD_DIR:-$root/build}
if [ -n "${MIEN_DATA:-}" ]; then
  MIEN_DATA=$(cd "$MIEN_DATA" && pwd)
  export MIEN_DATA
  echo "test: real-data tests read $MIEN_DATA" >&2
else
  echo "test: MIEN_DATA is unset: the data tests will skip" >&2
fi
cd "$build"
ctest --output-on-failure -j "$(nproc)" --timeout 600
# The readers' libFuzzer harnesses (tests/fuzz): each seed corpus replayed and each reader fuzzed
# for a few seconds, when clang is present (scripts/fuzz.sh for longer runs).
cd "$root"
MIEN_FUZZ_RUNS=${MIEN_FUZZ_RUNS:-3000} "$root/scripts/fuzz.sh"
