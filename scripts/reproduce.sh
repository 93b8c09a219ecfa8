#!/usr/bin/env bash
# Runs every experiment (experiments/*/run.sh) on the data and writes OUT/report.html: every table
# and figure with the commands that made them. Resumes where it stopped: an experiment whose
# inputs (its folder's files, the tools' binaries, the data path, the reduced flag) and outputs are
# unchanged since it finished is skipped, checked by their SHA-256 digests.
# usage: scripts/reproduce.sh [DATA] OUT      (DATA defaults to $MIEN_DATA)
#        MIEN_REDUCED=1 scripts/reproduce.sh ...   a small configuration (the data test's)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ $# -eq 1 ]; then data=${MIEN_DATA:-}; out=$1; elif [ $# -eq 2 ]; then data=$1; out=$2; else
  echo "usage: $0 [DATA] OUT" >&2; exit 2; fi
if [ -z "$data" ] || [ ! -d "$data/helen68" ]; then
  echo "reproduce: $data: not the data folder (no helen68/ in it); give DATA or set MIEN_DATA" >&2
  exit 1
fi
data=$(cd "$data" && pwd)
mkdir -p "$out" && out=$(cd "$out" && pwd)
tools=${MIEN_TOOLS:-$root/build/tools}
export MIEN_TOOLS=$tools
# Fixed time stamps in models and tables: the same inputs give byte-identical files.
export SOURCE_DATE_EPOCH=${SOURCE_DATE_EPOCH:-1796083200}
for t in mien-asm-train mien-asm-fit mien-eval mien-fap-learn mien-portrait mien-stylize; do
  [ -x "$tools/$t" ] || { echo "reproduce: $tools/$t is missing: run scripts/build.sh first" >&2; exit 1; }
done
experiments=(table1 figure4 landmarks mu fapu)
inputs_digest() {  # the experiment's own files, the tools, the data path and the flag
  {
    sha256sum "$root/experiments/lib.sh" "$root/experiments/$1"/* "$tools"/mien-* | awk '{ print $1 }'
    echo "$data ${MIEN_REDUCED:-0}"
  } | sha256sum | awk '{ print $1 }'
}
total_start=$(date +%s)
for e in "${experiments[@]}"; do
  dir="$out/$e"
  digest=$(inputs_digest "$e")
  if [ -f "$dir/.inputs" ] && [ "$(cat "$dir/.inputs")" = "$digest" ] && [ -f "$dir/.outputs" ] &&
    (cd "$dir" && sha256sum --quiet -c .outputs >/dev/null 2>&1); then
    echo "reproduce: $e: up to date, skipped"
    continue
  fi
  echo "reproduce: $e: running"
  rm -rf "$dir.partial" && mkdir -p "$dir.partial"
  start=$(date +%s)
  "$root/experiments/$e/run.sh" "$data" "$dir.partial"
  echo "$(($(date +%s) - start))" >"$dir.partial/seconds.txt"
  (cd "$dir.partial" && find . -type f ! -name '.outputs' ! -name '.inputs' | sort | xargs sha256sum >.outputs)
  echo "$digest" >"$dir.partial/.inputs"
  rm -rf "$dir" && mv "$dir.partial" "$dir"
  echo "reproduce: $e: done in $(cat "$dir/seconds.txt") s"
done
{
  cat <<HTML
<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>mien: reproduction report</title>
<style>
body { font-family: sans-serif; max-width: 1400px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }
th { background: #eee; } td:first-child, th:first-child { text-align: left; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
</style></head><body>
<h1>mien: reproduction of Song, Huang, Wang (2013) and ablations</h1>
<p>Data: $data$( [ "${MIEN_REDUCED:-0}" = 1 ] && echo " (reduced configuration)"). Tools: $tools.
Made by scripts/reproduce.sh on $(date -u +%Y-%m-%dT%H:%M:%SZ).</p>
HTML
  for e in "${experiments[@]}"; do
    cat "$out/$e/section.html"
    echo "<p><small>$e: $(cat "$out/$e/seconds.txt") s (experiments/$e/README.md)</small></p>"
  done
  echo "<p>Total time of the last runs: $(cat "$out"/*/seconds.txt | awk '{ s += $1 } END { print s }') s.</p>"
  echo "</body></html>"
} >"$out/report.html.partial"
mv "$out/report.html.partial" "$out/report.html"
echo "reproduce: wrote $out/report.html ($(($(date +%s) - total_start)) s this run)"
