#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with clang (ASan, UBSan) in the sanitizer tree
# build-asan/ (scripts/sanitize_build.sh), replays each seed corpus, then fuzzes each reader for
# SECONDS (default 10).
# Findings (crash-*, leak-*, timeout-*, oom-* files) are left in build-asan/findings/<reader>/; the
# script exits 1 if there is one. Without clang it says so and exits 0. With MIEN_FUZZ_RUNS=N each
# reader runs N inputs from a fixed seed instead of SECONDS (what scripts/test.sh does, so that
# the suite's outcome does not depend on the machine's speed).
# usage: scripts/fuzz.sh [SECONDS] [READER...]   (readers: pts list imglab manifest scheme image train_part boxes model fap_table)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-10}
shift || true
readers=("$@")
[ ${#readers[@]} -eq 0 ] && readers=(pts list imglab manifest scheme image train_part boxes model fap_table)
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ is not installed: the harnesses are not built (apt-get install clang)" >&2
  exit 0
fi
build=${MIEN_SANITIZE_BUILD_DIR:-$root/build-asan}
"$root/scripts/sanitize_build.sh" $(printf 'fuzz_%s ' "${readers[@]}")
# One reader: its corpus replayed, then fuzzed; prints its line and fails on a finding.
fuzz_reader() {
  local r=$1 corpus=$build/corpus/$1 findings=$build/findings/$1
  mkdir -p "$corpus" "$findings"
  cp -n "$root/tests/fuzz/seeds/$r/"* "$corpus/" 2>/dev/null || true
  [ "$r" = scheme ] && cp -n "$root"/models/schemes/*.yml "$corpus/"
  # Replay: every seed and every input kept from earlier runs must pass.
  if ! "$build/tests/fuzz/fuzz_$r" -runs=0 "$corpus" >"$findings/replay.log" 2>&1; then
    echo "fuzz: $r: the corpus replay failed (see $findings/replay.log)" >&2
    return 1
  fi
  local budget=(-max_total_time="$seconds")
  [ -n "${MIEN_FUZZ_RUNS:-}" ] && budget=(-runs="$MIEN_FUZZ_RUNS" -seed=1)
  if ! (cd "$findings" && "$build/tests/fuzz/fuzz_$r" "${budget[@]}" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 "$corpus" >"$findings/run.log" 2>&1); then
    echo "fuzz: $r: a finding (see $findings/run.log and the crash-* file there)" >&2
    return 1
  fi
  local runs time
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$findings/run.log" | grep -o '[0-9]*$')
  time=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$findings/run.log" | grep -o '[0-9]*$')
  echo "fuzz: $r: $runs inputs ($time per second), no finding" >&2
}
# The readers run side by side, one a core (each harness is one thread; with a fixed number of
# runs from a fixed seed the outcome does not depend on the order).
found=0
cores=$(nproc)
for ((i = 0; i < ${#readers[@]}; i += cores)); do
  pids=()
  for r in "${readers[@]:i:cores}"; do
    fuzz_reader "$r" &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || found=1; done
done
exit $found
