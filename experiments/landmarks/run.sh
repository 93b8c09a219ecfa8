#!/usr/bin/env bash
# The ASM trained on part of helen68/trainset and evaluated on the rest: NME table and CED
# curves from the detector's box and from the true box, with 90/95/98/99% of the shape variance,
# the classic and the robust (Ceres) shape fit, the 3-sigma and the paper's printed bound, and
# the robust fit's shape prior on and off (off: the paper's constraint alone); and the search: the
# paper's profile search, the supervised descent cascade (run once, and with its restarts: the
# default), and both (the cascade, then the profile search).
# usage: run.sh DATA OUT
set -euo pipefail
source "$(dirname "$0")/../lib.sh" "$@"
run "$root/scripts/split_helen.sh" "$data" "$out/split" >/dev/null
train_list="$out/split/helen_train.txt" test_list="$out/split/helen_test.txt"
variances=(0.98 0.90 0.95 0.99)
cascade=()
if [ "$reduced" = 1 ]; then
  cascade=(--cascade-starts 3)
  head -n 120 "$train_list" >"$out/split/train_small.txt" && train_list="$out/split/train_small.txt"
  head -n 20 "$test_list" >"$out/split/test_small.txt" && test_list="$out/split/test_small.txt"
  variances=(0.98 0.90)
fi
# One model, trained with the most variance asked; the others keep fewer of its shape modes at
# fit time (mien-asm-fit --variance), which is what training with less would give.
most=$(printf '%s\n' "${variances[@]}" | sort -g | tail -n 1)
model="$out/model_$most.yml"
run "$tools/mien-asm-train" --config "$cfg" --data "$train_list" --variance "$most" "${cascade[@]}" \
  --out "$model" -q >"$out/train_$most.txt"
echo "config,start,faces_fitted,mean_nme,median_nme,failure_0.08,failure_0.10,auc_0.08" >"$out/nme.csv"
evaluate() {  # evaluate NAME MODEL START FIT-OPTIONS...
  local name=$1 model=$2 start=$3
  shift 3
  local box=(--match-truth)
  [ "$start" = true ] && box=(--box-from-pts)
  run "$tools/mien-asm-fit" --model "$model" --out "$out/pred/$name" --list "$test_list" "${box[@]}" -q "$@" \
    >"$out/fit_$name.txt" 2>/dev/null || true
  run "$tools/mien-eval" landmarks --truth "$test_list" --pred "$out/pred/$name" --out "$out/eval/$name" \
    >"$out/eval_$name.txt"
  local fitted mean median fr8 fr10 auc
  fitted=$(awk '/^fitted/ { print $2 }' "$out/fit_$name.txt")
  mean=$(awk '/^NME/ { gsub(",", "", $4); print $4 }' "$out/eval_$name.txt")
  median=$(awk '/^NME/ { print $6 }' "$out/eval_$name.txt")
  fr8=$(awk '/^failure rate/ { print $3 }' "$out/eval_$name.txt")
  fr10=$(awk '/^failure rate/ { print $6 }' "$out/eval_$name.txt")
  auc=$(awk '/^AUC/ { print $2 }' "$out/eval_$name.txt")
  echo "$name,$start,$fitted,$mean,$median,$fr8,$fr10,$auc" >>"$out/nme.csv"
}
# The paper's profile search in every variant, then the cascade alone and before the search.
evaluate "v98_robust_detector" "$model" detector --search profile --variance 0.98
evaluate "v98_robust_truebox" "$model" true --search profile --variance 0.98
evaluate "v98_classic_detector" "$model" detector --search profile --method classic --variance 0.98
evaluate "v98_classic_truebox" "$model" true --search profile --method classic --variance 0.98
evaluate "v98_robust_paperbound_detector" "$model" detector --search profile --bound paper --variance 0.98
evaluate "v98_robust_noprior_detector" "$model" detector --search profile --prior 0 --variance 0.98
for v in "${variances[@]:1}"; do
  evaluate "v${v#0.}_robust_detector" "$model" detector --search profile --variance "$v"
done
evaluate "v98_cascade_detector" "$model" detector --search cascade --variance 0.98
evaluate "v98_cascade_truebox" "$model" true --search cascade --variance 0.98
evaluate "v98_both_detector" "$model" detector --search both --variance 0.98
# The cascade run once, without the restarts from the pose it found.
evaluate "v98_cascade_once_detector" "$model" detector --search cascade --variance 0.98 \
  --cascade-restarts 0
# The cascade's slower, more accurate fit options (chosen on a validation split, models/README.md):
# three start sizes kept by profile cost, and test-time mirroring on top.
evaluate "v98_cascade_scales_detector" "$model" detector --search cascade --variance 0.98 \
  --start-scales 0.8,1.25
evaluate "v98_cascade_scales_mirror_detector" "$model" detector --search cascade --variance 0.98 \
  --start-scales 0.8,1.25 --mirror-average
curves=()
for name in v98_robust_detector v98_robust_truebox v98_classic_detector v98_robust_noprior_detector \
  v98_cascade_once_detector v98_cascade_detector v98_both_detector v98_cascade_scales_detector; do
  curves+=(--curve "$name=$out/eval/$name/ced.csv")
done
run "$tools/mien-eval" ced "${curves[@]}" --title "HELEN held-out faces: CED" --out "$out/ced.png" -q
curves=()
for v in "${variances[@]}"; do
  name="v${v#0.}_robust_detector"
  curves+=(--curve "variance $v=$out/eval/$name/ced.csv")
done
run "$tools/mien-eval" ced "${curves[@]}" --title "HELEN held-out faces: shape variance kept" \
  --out "$out/ced_variance.png" -q
# Expressive faces (open mouths, raised brows) against their neutral ones, with the cascade from
# the detector's box: London smiling and neutral, Yale's expressions and normal faces. Their
# landmarks are dlib's (data README), not hand-placed: the figures are agreement with dlib.
ls "$data"/yale/*_{happy,sad,surprised,sleepy,wink}.png >"$out/split/yale_expressions.txt"
ls "$data"/yale/*_normal.png >"$out/split/yale_normal.txt"
echo "set,faces,fitted,mean_nme,median_nme,mouth_mean_nme,brows_mean_nme" >"$out/expressive.csv"
for set in london_smiling london_neutral yale_expressions yale_normal; do
  case $set in
    london_*) truth="$data/london/${set#london_}" ;;
    *) truth="$out/split/$set.txt" ;;
  esac
  run "$tools/mien-asm-fit" --model "$model" --out "$out/pred/$set" --list "$truth" --match-truth \
    --search cascade -q >/dev/null 2>&1 || true
  run "$tools/mien-eval" landmarks --truth "$truth" --pred "$out/pred/$set" --out "$out/eval/$set" -q \
    >/dev/null
  awk -F, -v set="$set" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { f[$1, "mean"] = $c["mean"]; f[$1, "median"] = $c["median"]
      f[$1, "faces"] = $c["faces"]; f[$1, "missing"] = $c["missing"] }
    END { printf "%s,%d,%d,%.4f,%.4f,%.4f,%.4f\n", set, f["overall", "faces"],
      f["overall", "faces"] - f["overall", "missing"], f["overall", "mean"], f["overall", "median"],
      f["mouth", "mean"], f["brows", "mean"] }' "$out/eval/$set/summary.csv" >>"$out/expressive.csv"
done
{
  echo "<h2>Landmarks: the ASM and its cascade on held-out HELEN faces</h2>"
  echo "<p>Trained on $(wc -l <"$train_list") images of helen68/trainset (scripts/split_helen.sh),"
  echo "tested on $(wc -l <"$test_list"). NME over the outer-eye-corner distance; faces the"
  echo "detector misses count as failures (failure rates), the means are over fitted faces.</p>"
  csv_table "$out/nme.csv"
  echo "<p><img src=\"landmarks/ced.png\" width=\"700\" alt=\"CED\">"
  echo "<img src=\"landmarks/ced_variance.png\" width=\"700\" alt=\"CED by variance\"></p>"
  echo "<h3>Expressive faces</h3>"
  echo "<p>The same model (the cascade, from the detector's box) on London's smiling and neutral"
  echo "faces and on Yale's expressions and normal faces. Their landmarks are dlib's, not"
  echo "hand-placed: the figures measure agreement with dlib's fit.</p>"
  csv_table "$out/expressive.csv"
  commands_html
} >"$out/section.html"
