#!/usr/bin/env bash
# The paper's Figure 4: four neutral faces, each as neutral, happy, sad and surprised (no set here
# shows anger), photos above portraits. The faces are London's; the ASM was trained on HELEN and
# the FAP table is learned here from Yale only, so no model has seen them.
# usage: run.sh DATA OUT
set -euo pipefail
source "$(dirname "$0")/../lib.sh" "$@"
# Four faces spread over the set: its 1st, 20th, 40th and 60th photo by name.
mapfile -t all < <(ls "$data/london/neutral/"*.jpg | sort)
faces=()
for i in 0 19 39 59; do faces+=("$(basename "${all[$i]}" .jpg)"); done
[ "$reduced" = 1 ] && faces=("${faces[0]}")
run "$root/scripts/yale_manifest.sh" "$data/yale" "$out/yale.csv" >/dev/null
run "$tools/mien-fap-learn" --set "$out/yale.csv" --scheme ibug68-extended --out "$out/yale_table.yml" -q >/dev/null
inputs=()
for f in "${faces[@]}"; do inputs+=("$data/london/neutral/$f.jpg"); done
run "$tools/mien-portrait" --config "$cfg" --fap "$out/yale_table.yml" \
  --out "$out/faces" -q "${inputs[@]}" 2>"$out/portrait_warnings.txt"
{
  echo "<h2>Figure 4: neutral faces as neutral, happy, sad and surprised</h2>"
  echo "<p>Each group: photos above, portraits below; neutral first. Faces from the London set"
  echo "(DeBruine &amp; Jones 2017, CC BY 4.0), unseen by the ASM (HELEN) and by the FAP table (Yale)."
  echo "The paper shows anger; none of the sets here has it.</p>"
  for f in "${faces[@]}"; do
    echo "<p><img src=\"figure4/faces/$f/sheet.png\" width=\"900\" alt=\"face $f\"></p>"
  done
  if [ -s "$out/portrait_warnings.txt" ]; then
    echo "<p>Warnings:</p><pre>"; cat "$out/portrait_warnings.txt"; echo "</pre>"
  fi
  commands_html
} >"$out/section.html"
