#!/usr/bin/env bash
# --shard K/N: the parts of a batch, run one by one, with GNU parallel and as Slurm array tasks
# (scripts/slurm_portraits.sbatch run with the task variables set), together give the files of
# one run, byte for byte (report.json of mien-portrait without its timings; mien-asm-train's
# parts merged into one model); every input lands
# in exactly one part; mien-eval landmarks merges the parts' prediction folders into the
# evaluation of one folder; bad --shard values are usage errors.
# usage: test_shards.sh TOOLS_DIR SOURCE_DIR
set -u
tools=$1
src=$2
source "$src/tests/cli/lib.sh"
mkdir -p "$work/in"
for i in 1 2 3 4 5 6 7; do cp "$src/data/samples/astronaut.png" "$work/in/face_$i.png"; done
images=("$work"/in/face_*.png)

# mien-asm-fit: one run, then three parts into one folder and into three folders.
"$tools/mien-asm-fit" -q --out "$work/fit_one" "${images[@]}" >/dev/null 2>&1 && ok || fail "fit one run"
for k in 1 2 3; do
  "$tools/mien-asm-fit" -q --shard "$k/3" --out "$work/fit_parts" "${images[@]}" >/dev/null 2>&1 &&
    ok || fail "fit part $k/3"
  "$tools/mien-asm-fit" -q --shard "$k/3" --out "$work/fit_part_$k" "${images[@]}" >/dev/null 2>&1 ||
    fail "fit part $k/3 alone"
done
diff -r "$work/fit_one" "$work/fit_parts" >/dev/null && ok || fail "three parts differ from one run"
total=0
for k in 1 2 3; do total=$((total + $(find "$work/fit_part_$k" -name '*.pts' | wc -l))); done
[ "$total" = 7 ] && ok || fail "the parts hold $total predictions, not 7 (an input in two parts or none)"
[ "$(find "$work/fit_part_2" -name '*.pts' | wc -l)" -lt 7 ] && ok || fail "part 2/3 fitted everything"

# mien-eval landmarks: the three folders merged = the one folder (the one run is the truth here).
truth=$work/truth
mkdir -p "$truth"
for f in "${images[@]}"; do cp "$f" "$truth/"; done
cp "$work"/fit_one/*.pts "$truth/"
"$tools/mien-eval" landmarks --truth "$truth" --pred "$work/fit_one" --out "$work/eval_one" >/dev/null 2>&1
"$tools/mien-eval" landmarks --truth "$truth" --pred "$work/fit_part_1" --pred "$work/fit_part_2" \
  --pred "$work/fit_part_3" --out "$work/eval_parts" >/dev/null 2>&1 && ok || fail "merged evaluation"
for f in per_image.csv ced.csv; do
  cmp -s "$work/eval_one/$f" "$work/eval_parts/$f" && ok || fail "merged $f differs"
done
check "a stem in two folders" 1 "a second prediction" -- "$tools/mien-eval" landmarks --truth "$truth" \
  --pred "$work/fit_one" --pred "$work/fit_parts"

# mien-asm-train: three parts (with GNU parallel where present) merged in any order = one run's
# model, byte for byte (SOURCE_DATE_EPOCH fixes the model's date); parts that do not make one
# run are refused by name.
mkdir -p "$work/train_set"
for i in 1 2 3 4 5 6 7; do
  cp "${images[$((i - 1))]}" "$work/train_set/"
  # Every copy's landmarks moved differently, so that the shapes vary.
  awk -v i="$i" 'NF == 2 && $1 + 0 == $1 { printf "%.3f %.3f\n", $1 + i * sin(NR), $2 + i * cos(3 * NR) / 2; next } { print }' \
    "$work/fit_one/face_$i.pts" >"$work/train_set/face_$i.pts"
done
export SOURCE_DATE_EPOCH=1796083200
train=("$tools/mien-asm-train" -q --data "$work/train_set" --mirror --levels 2)
"${train[@]}" --out "$work/model_one.yml" >/dev/null 2>&1 && ok || fail "train one run"
if command -v parallel >/dev/null; then
  parallel --halt now,fail=1 "${train[@]}" --shard {}/3 --out "$work/part_{}.yml" ::: 1 2 3 \
    >/dev/null 2>&1 && ok || fail "GNU parallel training parts"
else
  for k in 1 2 3; do "${train[@]}" --shard "$k/3" --out "$work/part_$k.yml" >/dev/null 2>&1; done
fi
merge=("$tools/mien-asm-train" -q --mirror --levels 2)
"${merge[@]}" --merge "$work/part_3.yml" --merge "$work/part_1.yml" --merge "$work/part_2.yml" \
  --out "$work/model_merged.yml" >/dev/null 2>&1 && ok || fail "merge the training parts"
cmp -s "$work/model_one.yml" "$work/model_merged.yml" && ok || fail "the merged model differs from one run's"
# The same parts as Slurm array tasks (scripts/slurm_train.sbatch), merged from a glob.
for task in 0 1 2; do
  SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_TASK_COUNT=3 MIEN_TOOLS=$tools bash "$src/scripts/slurm_train.sbatch" \
    "$work/train_set" "$work/slurm_parts" -q --mirror --levels 2 >/dev/null 2>&1 && ok || fail "slurm training task $task"
done
"${merge[@]}" --merge "$work"/slurm_parts/part_*.yml --out "$work/model_slurm.yml" >/dev/null 2>&1 &&
  ok || fail "merge the Slurm parts"
cmp -s "$work/model_one.yml" "$work/model_slurm.yml" && ok || fail "the Slurm parts' model differs from one run's"
check "a training part missing" 1 "part 2 of 3 is not given" -- "${merge[@]}" --merge "$work/part_1.yml" \
  --merge "$work/part_3.yml" --out "$work/m.yml"
check "a merge with other options" 1 "sampled with other options" -- "$tools/mien-asm-train" -q \
  --merge "$work/part_1.yml" --merge "$work/part_2.yml" --merge "$work/part_3.yml" --out "$work/m.yml"
check "--merge with --data" 2 "give it no --data" -- "${merge[@]}" --merge "$work/part_1.yml" \
  --data "$work/train_set" --out "$work/m.yml"
check "a merge onto its part" 2 "refusing to overwrite" -- "${merge[@]}" --merge "$work/part_1.yml" \
  --out "$work/part_1.yml"
unset SOURCE_DATE_EPOCH

# mien-eval warp parts that cannot be read are named (tests/data/test_shards_data.sh merges real
# ones and compares them with one run).
mkdir -p "$work/warp_bad"
printf '{"format": "mien.warp_part", "format_version": 1, "part": 1, "parts": 1, "sheet_rows": 0,
 "header": {}, "cases": [{"place": 0, "mu_x": "many"}]}\n' >"$work/warp_bad/part.json"
check "a warp part that is not one" 1 "$work/warp_bad/part.json: not a valid warp evaluation part" -- \
  "$tools/mien-eval" warp --merge "$work/warp_bad" --out "$work/warp_x"
check "a warp part folder that is missing" 1 "$work/none/part.json: cannot open" -- \
  "$tools/mien-eval" warp --merge "$work/none" --out "$work/warp_x"
check "a warp merge with --set" 2 "give it no --set" -- \
  "$tools/mien-eval" warp --merge "$work/warp_bad" --set "$work/in" --out "$work/warp_x"

# mien-portrait: one run, GNU parallel over four parts, and Slurm array tasks.
portrait=(-q --no-stylize --expressions happy)
"$tools/mien-portrait" "${portrait[@]}" --out "$work/p_one" "${images[@]}" >/dev/null 2>&1 && ok ||
  fail "portrait one run"
if command -v parallel >/dev/null; then
  parallel --halt now,fail=1 "$tools/mien-portrait" "${portrait[@]}" --shard {}/4 --out "$work/p_parallel" \
    "${images[@]}" ::: 1 2 3 4 >/dev/null 2>&1 && ok || fail "GNU parallel parts"
else
  echo "GNU parallel is not installed: the parts run one after another"
  for k in 1 2 3 4; do
    "$tools/mien-portrait" "${portrait[@]}" --shard "$k/4" --out "$work/p_parallel" "${images[@]}" >/dev/null 2>&1
  done
fi
printf '%s\n' "${images[@]}" >"$work/list.txt"
for task in 0 1; do
  SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_TASK_COUNT=2 MIEN_TOOLS=$tools \
    bash "$src/scripts/slurm_portraits.sbatch" "$work/list.txt" "$work/p_slurm" "${portrait[@]}" \
    >/dev/null 2>&1 && ok || fail "slurm task $task"
done
untimed() {  # report.json without the timings and the time of the run
  /usr/bin/python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); r.pop("ms", None); r["run"].pop("created"); print(json.dumps(r, sort_keys=True))' "$1"
}
for merged in p_parallel p_slurm; do
  same=1
  for f in $(cd "$work/p_one" && find . -type f | sort); do
    case "$f" in
      */report.json) [ "$(untimed "$work/p_one/$f")" = "$(untimed "$work/$merged/$f")" ] || same=0 ;;
      *) cmp -s "$work/p_one/$f" "$work/$merged/$f" || same=0 ;;
    esac
  done
  [ "$(cd "$work/$merged" && find . -type f | wc -l)" = "$(cd "$work/p_one" && find . -type f | wc -l)" ] || same=0
  [ $same = 1 ] && ok || fail "$merged: the parts' files differ from one run's"
done

for bad in 0/3 4/3 3 a/b 1/0 -1/2 1/1000000; do
  check "--shard $bad" 2 "--shard" -- "$tools/mien-asm-fit" --shard "$bad" --out "$work/x" "${images[0]}"
done
finish
