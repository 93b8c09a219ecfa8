#!/usr/bin/env bash
# The FAPU choices and the learning rules, learned on one set and tested on another (London ->
# Yale and back, happy): which normalisation carries across people and sets.
# usage: run.sh DATA OUT
set -euo pipefail
source "$(dirname "$0")/../lib.sh" "$@"
run "$root/scripts/yale_manifest.sh" "$data/yale" "$out/yale.csv" >/dev/null
declare -A sets=([london]="$data/london" [yale]="$out/yale.csv")
echo "learned_on,tested_on,rule,fapu,error_mouth,baseline_mouth,ratio_mouth,error_all,ratio_all,ssim" >"$out/fapu.csv"
for rule in mean-shape paired; do
  for fapu in paper inter-ocular pixels; do
    for from in london yale; do
      to=$([ $from = london ] && echo yale || echo london)
      table="$out/tables/${from}_${rule}_${fapu}.yml"
      mkdir -p "$out/tables"
      run "$tools/mien-fap-learn" --config "$cfg" --rule "$rule" --fapu "$fapu" --set "${sets[$from]}" \
        --out "$table" -q >/dev/null
      ev="$out/eval/${from}_to_${to}_${rule}_${fapu}"
      run "$tools/mien-eval" warp --fap "$table" --set "${sets[$to]}" --out "$ev" --sheet-rows 0 -q >/dev/null
      awk -F, -v a="$from" -v b="$to" -v r="$rule" -v f="$fapu" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        $1 == "happy" { printf "%s,%s,%s,%s,%.4f,%.4f,%.3f,%.4f,%.3f,%.3f\n", a, b, r, f, $c["error_mouth"],
          $c["baseline_mouth"], $c["ratio_mouth"], $c["error_all"], $c["ratio_all"], $c["ssim"] }' \
        "$ev/summary.csv" >>"$out/fapu.csv"
    done
  done
done
{
  echo "<h2>FAPU and learning rule: what carries across sets</h2>"
  echo "<p>Happy, learned on one set with each rule and unit, applied (mu 1) to every subject of the"
  echo "other set; error against the subject's real smile, over the error of no change.</p>"
  csv_table "$out/fapu.csv"
  commands_html
} >"$out/section.html"
