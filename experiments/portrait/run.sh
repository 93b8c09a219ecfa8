#!/usr/bin/env bash
# The portrait filter (eq 14) on real faces, per style and with the halo guard off (the raw eq
# 14): the tone kept, the fine texture flattened, the long edges' contrast and halos, measured
# inside each face's landmarks, on the 1 MP London photos and the small Yale ones.
# usage: run.sh DATA OUT
set -euo pipefail
source "$(dirname "$0")/../lib.sh" "$@"
london=("$data/london/neutral" "$data/london/smiling")
if [ "$reduced" = 1 ]; then  # six London photos
  find "$data/london/neutral" -name '*.jpg' | sort | head -n 6 >"$out/london6.txt"
  london=("$out/london6.txt")
fi
declare -A sets=([london]="${london[*]/#/--data=}" [yale]="--data=$data/yale")
echo "set,variant,faces,tone_shift_mean,tone_shift_worst,flat_texture_mean,flat_texture_worst,edge_contrast_mean,edge_contrast_least,halo_fraction_worst,halo_max" >"$out/portrait.csv"
for set in london yale; do
  for variant in soft portrait sketch raw-eq14; do
    args=(--style "${variant/raw-eq14/portrait}")
    [ "$variant" = raw-eq14 ] && args+=(--halo-radius 0)
    ev="$out/eval/${set}_$variant"
    mkdir -p "$out/eval"
    # shellcheck disable=SC2086  # the set's --data options, one word each
    run "$tools/mien-eval" portrait --config "$cfg" ${sets[$set]} "${args[@]}" --out "$ev" -q \
      >/dev/null 2>"$ev.stderr.txt" || [ $? = 3 ]  # 3: some Yale photos have no landmarks
    tail -n 1 "$ev/summary.csv" | sed "s/^/$set,$variant,/" >>"$out/portrait.csv"
  done
done
{
  echo "<h2>The portrait filter on real faces</h2>"
  echo "<p>Each style, and the default without its halo guard (the raw eq 14), measured inside the"
  echo "hull of each face's landmarks: tone shift in grey levels, fine texture (luma minus its"
  echo "2 px blur) kept in the flattest half of the face, contrast of the strongest tenth of the"
  echo "edges, and halo pixels (over 4 grey levels outside the input's 9 x 9 range).</p>"
  csv_table "$out/portrait.csv"
  commands_html
} >"$out/section.html"
