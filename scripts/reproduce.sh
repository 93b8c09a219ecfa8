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
missing_tools() {
  for t in mien-asm-train mien-asm-fit mien-eval mien-fap-learn mien-portrait mien-stylize; do
    [ -x "$tools/$t" ] || echo "$t"
  done
}
if [ -n "$(missing_tools)" ]; then
  # A fresh clone: install what is missing and build, as scripts/test.sh does. Tools given by
  # $MIEN_TOOLS elsewhere are the user's: say which are missing instead.
  [ "$tools" = "$root/build/tools" ] || {
    echo "reproduce: $tools lacks $(missing_tools | tr '\n' ' ')(MIEN_TOOLS)" >&2; exit 1; }
  echo "reproduce: the tools are not built: scripts/setup.sh, then scripts/build.sh" >&2
  "$root/scripts/setup.sh" --with-browser
  "$root/scripts/build.sh"
fi
experiments=(table1 figure4 landmarks mu fapu portrait)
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
# The paragraphs of an experiment's README that begin with **Question.**, **Paper.** or
# **Found.**, as HTML (the bold, code and pipe tables of the markdown they are written in).
readme_html() {
  awk -v want="$2" '
    function inline(t) {
      gsub(/&/, "\\&amp;", t); gsub(/</, "\\&lt;", t); gsub(/>/, "\\&gt;", t)
      while (match(t, /\*\*[^*]+\*\*/)) t = substr(t, 1, RSTART - 1) "<b>" substr(t, RSTART + 2, RLENGTH - 4) "</b>" substr(t, RSTART + RLENGTH)
      while (match(t, /`[^`]+`/)) t = substr(t, 1, RSTART - 1) "<code>" substr(t, RSTART + 1, RLENGTH - 2) "</code>" substr(t, RSTART + RLENGTH)
      return t
    }
    function flush() {
      if (para != "") print "<p>" inline(para) "</p>"
      para = ""
    }
    /^\*\*[A-Za-z]+\.\*\*/ { flush(); keep = index(want, substr($0, 3, index(substr($0, 3), ".") - 1)) > 0 }
    /^#/ { flush(); keep = 0; next }
    /^$/ { flush(); if (intable) { print "</table>"; intable = 0 } next }
    !keep { next }
    /^\|/ {
      flush()
      if ($0 ~ /^\|[-| :]+\|$/) next
      n = split($0, c, "|")
      if (!intable) { print "<table>"; intable = 1; tag = "th" } else tag = "td"
      printf "<tr>"; for (i = 2; i < n; i++) printf "<%s>%s</%s>", tag, inline(c[i]), tag; print "</tr>"
      next
    }
    { para = para (para == "" ? "" : " ") $0 }
    END { flush(); if (intable) print "</table>" }' "$1"
}
commit=$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)
cpu=$(awk -F': ' '/^model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null)
memory=$(awk '/^MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo 2>/dev/null)
{
  cat <<HTML
<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>mien: reproduction report</title>
<style>
body { font-family: sans-serif; max-width: 1400px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: left; }
th { background: #eee; } td.n { text-align: right; font-variant-numeric: tabular-nums; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
.readme { background: #f4f7fb; border-left: 4px solid #8aa; padding: 0.2em 1em; }
</style></head><body>
<h1>mien: reproduction of Song, Huang, Wang (2013) and ablations</h1>
<p>Commit $commit; data $data$( [ "${MIEN_REDUCED:-0}" = 1 ] && echo " (reduced configuration)");
tools $tools. Machine: $(uname -srm), $(nproc) cores${cpu:+ ($cpu)}${memory:+, $memory}.
Made by scripts/reproduce.sh on $(date -u +%Y-%m-%dT%H:%M:%SZ).</p>
<h2>Contents</h2><ol>
HTML
  for e in "${experiments[@]}"; do
    title=$(sed -n '1s/^# [^:]*: //p' "$root/experiments/$e/README.md")
    echo "<li><a href=\"#$e\">$e: $title</a></li>"
  done
  echo "</ol>"
  for e in "${experiments[@]}"; do
    echo "<section id=\"$e\">"
    echo "<div class=\"readme\">"
    readme_html "$root/experiments/$e/README.md" "Question Paper Found"
    echo "<p><small>From experiments/$e/README.md: the finding as measured when it was written; the"
    echo "tables below are this run's.</small></p></div>"
    cat "$out/$e/section.html"
    echo "<p><small>$e: $(cat "$out/$e/seconds.txt") s</small></p>"
    echo "</section>"
  done
  echo "<p>Total time of the last runs: $(cat "$out"/*/seconds.txt | awk '{ s += $1 } END { print s }') s.</p>"
  echo "</body></html>"
} >"$out/report.html.partial"
mv "$out/report.html.partial" "$out/report.html"
echo "reproduce: wrote $out/report.html ($(($(date +%s) - total_start)) s this run)"
