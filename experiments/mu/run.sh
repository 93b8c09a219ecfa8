#!/usr/bin/env bash
# The exaggeration factor mu (eq 8): leave-one-subject-out landmark error against the real
# expression, per region, SSIM against the real photo and fold-overs, for mu in
# {1, 1.25, 1.5, 2, 2.5, 3} and for mu_x != mu_y; the mu that minimises the error per expression.
# usage: run.sh DATA OUT
set -euo pipefail
source "$(dirname "$0")/../lib.sh" "$@"
mus=()
[ "$reduced" = 1 ] && mus=(--mu 1,2)
run "$root/scripts/yale_manifest.sh" "$data/yale" "$out/yale.csv" >/dev/null
run "$tools/mien-eval" warp --config "$cfg" "${mus[@]}" --set "$data/london" --out "$out/london" -q >/dev/null
run "$tools/mien-eval" warp --config "$cfg" "${mus[@]}" --set "$out/yale.csv" --out "$out/yale" -q >/dev/null
# mu_x != mu_y on Yale: the mouth widens (x) and opens (y) by different factors.
run "$tools/mien-eval" warp --learn --scheme ibug68-extended --mu-x 1,1.5,1,2,1 --mu-y 1,1,1.5,1,2 \
  --set "$out/yale.csv" --out "$out/yale_xy" --sheet-rows 0 -q >/dev/null
# The best mu per expression: the smallest error / no-change ratio over all points.
summarise() {  # summarise SET SUMMARY.csv
  awk -F, -v set="$1" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { r = $col["ratio_all"]; if (!($1 in best) || r < best[$1]) { best[$1] = r; mu[$1] = $2 "/" $3;
        mouth[$1] = $col["ratio_mouth"]; ssim[$1] = $col["ssim"]; base[$1] = $col["ssim_baseline"] } }
    END { for (e in best) printf "%s,%s,%s,%.4f,%.4f,%.4f,%.4f\n", set, e, mu[e], best[e], mouth[e], ssim[e], base[e] }' "$2"
}
{
  echo "set,expression,best_mu_x/mu_y,error_ratio_all,error_ratio_mouth,ssim,ssim_neutral"
  summarise london "$out/london/summary.csv" | sort
  summarise yale "$out/yale/summary.csv" | sort
  summarise yale_mu_x_mu_y "$out/yale_xy/summary.csv" | sort
} >"$out/best_mu.csv"
{
  echo "<h2>mu: how much to exaggerate</h2>"
  echo "<p>Leave one subject out (learn on the others with the paper's rule on the extended groups,"
  echo "synthesise from the held-out subject's neutral face, compare with the real expression)."
  echo "Error ratio: landmark error against the real expression over the error of no change"
  echo "(below 1: better than leaving the face neutral).</p>"
  csv_table "$out/best_mu.csv"
  echo "<p><img src=\"mu/london/mu.png\" width=\"600\" alt=\"London\"><img src=\"mu/yale/mu.png\" width=\"600\" alt=\"Yale\"></p>"
  echo "<p>Per mu: <a href=\"mu/london/summary.csv\">London</a>, <a href=\"mu/yale/summary.csv\">Yale</a>,"
  echo "<a href=\"mu/yale_xy/summary.csv\">Yale, mu_x != mu_y</a>. Contact sheets:"
  echo "<a href=\"mu/london/sheet.png\">London</a>, <a href=\"mu/yale/sheet.png\">Yale</a>.</p>"
  commands_html
} >"$out/section.html"
