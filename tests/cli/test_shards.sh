#!/usr/bin/env bash
# --shard K/N: the parts of a batch, run one by one, with GNU parallel and as Slurm array tasks
# (scripts/slurm_portraits.sbatch run with the task variables set), together give the files of
# one run, byte for byte (report.json of mien-portrait without its timings); every input lands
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
untimed() {  # report.json without the timings
  /usr/bin/python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); r.pop("ms", None); print(json.dumps(r, sort_keys=True))' "$1"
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
