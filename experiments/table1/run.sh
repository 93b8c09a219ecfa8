#!/usr/bin/env bash
# Table 1 of the paper regenerated from the scheme files for both landmark orders, and the
# learned T per expression and FAP group, with its spread over subjects.
# usage: run.sh DATA OUT
set -euo pipefail
source "$(dirname "$0")/../lib.sh" "$@"
for scheme in xm2vts68 ibug68 ibug68-extended; do
  run "$tools/mien-fap-learn" --scheme "$scheme" --table1 "$out/table1_$scheme.csv" -q >/dev/null
done
# The paper's Table 1 as printed (paper_table1.csv: its commas between points written as ";")
# beside the one the xm2vts68 scheme gives, row for row.
awk -F, 'NR == FNR { if (FNR > 1) { p = $2; gsub(/ /, "", p); o = $4; sub(/-axis/, "", o);
    paper[$1] = p "," $3 "," o; printed[$1] = $2 "," $3 "," $4 } next }
  FNR == 1 { print "FAP,paper: control FDP,paper: FAPU,paper: orient,ours: points,ours: FAPU,ours: axis,same"; next }
  { q = $3; gsub(/ /, "", q); ours = q "," $4 "," $5
    print $1 "," printed[$1] "," $3 "," $4 "," $5 "," (paper[$1] == ours ? "yes" : "NO") }' \
  "$(dirname "$0")/paper_table1.csv" "$out/table1_xm2vts68.csv" >"$out/table1_paper_vs_ours.csv"
run "$root/scripts/yale_manifest.sh" "$data/yale" "$out/yale.csv" >/dev/null
run "$tools/mien-fap-learn" --config "$cfg" --set "$data/london" --set "$out/yale.csv" \
  --out "$out/table.yml" --groups "$out/learned_t.csv" -q >/dev/null
{
  echo "<h2>Table 1: FAP, FAPU and their control points</h2>"
  echo "<p>From the scheme files (0-based points). The paper's XM2VTS order (xm2vts68) reproduces"
  echo "its printed Table 1; ibug68 is the same table on the iBUG/300-W order of the data;"
  echo "ibug68-extended adds three groups (mouth x, jaw y, brows x).</p>"
  echo "<h3>The paper's printed Table 1 beside ours (xm2vts68)</h3>"
  csv_table "$out/table1_paper_vs_ours.csv"
  for scheme in xm2vts68 ibug68 ibug68-extended; do
    echo "<h3>$scheme</h3>"
    csv_table "$out/table1_$scheme.csv"
  done
  echo "<h3>Learned T per expression and group (London + Yale, the paper's rule, Table 1 on ibug68)</h3>"
  echo "<p>mean_abs_t: mean |T| over the group's points along its axis, in its FAPU;"
  echo "mean_spread: the mean standard deviation of T over subjects; agreement: the mean inner"
  echo "product of two subjects' own moves over the mean squared move (1: alike, 0: unrelated; left"
  echo "out one subject at a time, the others' mean beats no move above 1/agreement_subjects)"
  echo "(<a href=\"table1/learned_t.csv\">CSV</a>).</p>"
  csv_table "$out/learned_t.csv"
  commands_html
} >"$out/section.html"
