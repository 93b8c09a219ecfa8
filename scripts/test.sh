#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole ctest suite.
# Set MIEN_DATA to ../shared/data (or another copy) to run the real-data tests too.
# usage: scripts/test.sh [--sanitize [--all]]
#   --sanitize: build build-asan/ with AddressSanitizer and UBSan (scripts/sanitize_build.sh: clang
#   when present, which also builds the fuzz harnesses there) and run the unit and cli labels there
#   (what CI runs). With --all the real-data tests are built there too and the whole suite runs
#   (with MIEN_DATA set; slow under the sanitizers).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "--sanitize" ]; then
  labels=(-L 'unit|cli')
  if [ "${2:-}" = "--all" ]; then
    labels=()
    export MIEN_SANITIZE_DATA_TESTS=ON
    [ -n "${MIEN_DATA:-}" ] && MIEN_DATA=$(cd "$MIEN_DATA" && pwd) && export MIEN_DATA
  fi
  "$root/scripts/setup.sh"
  "$root/scripts/sanitize_build.sh"
  cd "${MIEN_SANITIZE_BUILD_DIR:-$root/build-asan}"
  # Leaks are reported by LeakSanitizer at exit; halt on the first UBSan report too.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --output-on-failure -j "$(nproc)" --timeout 1800 "${labels[@]}"
  exit 0
fi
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
