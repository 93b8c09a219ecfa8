#!/usr/bin/env bash
# A reduced configuration of every experiment end to end (scripts/reproduce.sh with
# MIEN_REDUCED=1): every table, figure and the report are written, a second run skips every
# finished experiment, and the report renders in a headless browser (Debian chromium; skipped
# with a message where it is absent).
# usage: test_experiments.sh TOOLS_DIR SOURCE_DIR      (needs MIEN_DATA; skips without it)
set -u
tools=$1
src=$2
if [ -z "${MIEN_DATA:-}" ]; then
  echo "MIEN_DATA is unset: experiments test skipped"
  exit 0
fi
source "$src/tests/cli/lib.sh"

if MIEN_TOOLS=$tools MIEN_REDUCED=1 "$src/scripts/reproduce.sh" "$MIEN_DATA" "$work/out" >"$work/log1.txt" 2>&1; then ok; else
  fail "reproduce.sh failed"; cat "$work/log1.txt"; fi
for f in report.html table1/table1_xm2vts68.csv table1/learned_t.csv figure4/faces/001/sheet.png \
  landmarks/nme.csv landmarks/ced.png landmarks/ced_variance.png mu/best_mu.csv mu/london/mu.png \
  fapu/fapu.csv portrait/portrait.csv; do
  [ -s "$work/out/$f" ] && ok || fail "missing $f"
done
# Table 1 of the paper, from the xm2vts68 scheme, row for row.
grep -q '^1,mouth,48-65,MNSO,Y$' "$work/out/table1/table1_xm2vts68.csv" && ok || fail "Table 1 row 1"
grep -q '^5,eyelids,28; 30; 33; 35,IRISDO,Y$' "$work/out/table1/table1_xm2vts68.csv" && ok || fail "Table 1 row 5"
# The landmark table has a row per configuration, with numbers.
[ "$(grep -c '_detector,detector,[0-9]*,0\.' "$work/out/landmarks/nme.csv")" -ge 4 ] && ok || fail "landmarks rows"
# The report reads like a results section: contents, the commit and machine, per experiment its
# question, the paper's figure and the finding; the paper's Table 1 beside ours, equal row for row.
[ "$(grep -c '<section id=' "$work/out/report.html")" = 6 ] && ok || fail "report: not a section per experiment"
grep -q '<h2>Contents</h2>' "$work/out/report.html" && grep -q '^<p>Commit ' "$work/out/report.html" &&
  grep -q 'cores' "$work/out/report.html" && ok || fail "report: no contents, commit or machine"
[ "$(grep -c '<b>Question.</b>' "$work/out/report.html")" = 6 ] && [ "$(grep -c '<b>Found.</b>' "$work/out/report.html")" = 6 ] &&
  [ "$(grep -c '<b>Paper.</b>' "$work/out/report.html")" = 6 ] && ok || fail "report: an experiment lacks its question, paper or finding"
[ "$(grep -c ',yes$' "$work/out/table1/table1_paper_vs_ours.csv")" = 5 ] && ok || fail "Table 1 differs from the paper's"
grep -q 'reproduce: landmarks: step 2: ' "$work/log1.txt" && ok || fail "reproduce.sh does not say which step runs"
! grep -q 'reproduce: ' "$work/out/figure4/section.html" && ok || fail "step lines landed in an experiment's output"
[ -z "$(find "$work/out" -name '*%*')" ] && ok || fail "output file names with %"
! grep -q 'e-0[0-9]<' "$work/out/report.html" && ok || fail "report: unrounded numbers"
# Every image the report shows exists.
for img in $(grep -o 'src="[^"]*"' "$work/out/report.html" | sed 's/src="//; s/"$//'); do
  [ -s "$work/out/$img" ] && ok || fail "report image $img missing"
done
# Resume: nothing to do the second time.
MIEN_TOOLS=$tools MIEN_REDUCED=1 "$src/scripts/reproduce.sh" "$MIEN_DATA" "$work/out" >"$work/log2.txt" 2>&1
[ "$(grep -c 'up to date, skipped' "$work/log2.txt")" = 6 ] && ok || { fail "second run did not skip"; cat "$work/log2.txt"; }
# Deterministic, whatever the thread count: byte-identical models and tables.
export SOURCE_DATE_EPOCH=1796083200
head -n 40 "$work/out/landmarks/split/helen_train.txt" >"$work/train40.txt"
for t in 1 2; do
  "$tools/mien-asm-train" --data "$work/train40.txt" --out "$work/asm_$t.yml" --threads $t -q >/dev/null 2>&1
  "$tools/mien-fap-learn" --set "$MIEN_DATA/london" --out "$work/fap_$t.yml" --threads $t -q >/dev/null 2>&1
done
cmp -s "$work/asm_1.yml" "$work/asm_2.yml" && ok || fail "ASM models differ between 1 and 2 threads"
cmp -s "$work/fap_1.yml" "$work/fap_2.yml" && ok || fail "FAP tables differ between 1 and 2 threads"
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "chromium is not installed: the headless rendering check of report.html is skipped"
else
  "$browser" --headless --no-sandbox --disable-gpu --window-size=1400,2000 \
    --screenshot="$work/report.png" "file://$work/out/report.html" >/dev/null 2>&1
  [ -s "$work/report.png" ] && ok || fail "chromium did not render report.html"
fi
finish
