#!/usr/bin/env bash
# Sharded runs on real data are one run byte for byte: training on HELEN in two parts
# (mien-asm-train --shard 1/2, 2/2, then --merge; the profile statistics are exact sums, the
# shapes merge in list order), and the leave-one-subject-out warp evaluation of London subjects in
# three parts with GNU parallel (mien-eval warp --shard, then --merge; every file of the report).
# usage: test_shards_data.sh TOOLS_DIR SOURCE_DIR      (needs MIEN_DATA; skips without it)
set -u
tools=$1
src=$2
if [ -z "${MIEN_DATA:-}" ]; then
  echo "MIEN_DATA is unset: shards data test skipped"
  exit 0
fi
source "$src/tests/cli/lib.sh"
"$src/scripts/split_helen.sh" "$MIEN_DATA" "$work/split" >/dev/null
head -n 60 "$work/split/helen_train.txt" >"$work/train.txt"
export SOURCE_DATE_EPOCH=1796083200
train=("$tools/mien-asm-train" -q --mirror)
"${train[@]}" --data "$work/train.txt" --out "$work/one.yml" >/dev/null && ok || fail "one run"
for k in 1 2; do
  "${train[@]}" --data "$work/train.txt" --shard "$k/2" --out "$work/part_$k.yml" >"$work/part_$k.txt" &&
    ok || fail "part $k/2"
done
grep -q "images: [1-9][0-9]* of the 60 listed" "$work/part_1.txt" && ok || fail "part 1 holds no images"
"${train[@]}" --merge "$work/part_2.yml" --merge "$work/part_1.yml" --out "$work/merged.yml" \
  >/dev/null && ok || fail "merge"
cmp "$work/one.yml" "$work/merged.yml" && ok || fail "the merged model differs from one run's"

# Twelve London subjects, neutral and smiling.
echo "image,subject,expression" >"$work/london.csv"
for s in 001 002 003 004 005 006 007 008 009 010 011 012; do
  echo "$MIEN_DATA/london/neutral/$s.jpg,$s,neutral" >>"$work/london.csv"
  echo "$MIEN_DATA/london/smiling/$s.jpg,$s,happy" >>"$work/london.csv"
done
warp=("$tools/mien-eval" warp -q --learn --scheme ibug68-extended --set "$work/london.csv" --mu 1,2)
"${warp[@]}" --out "$work/warp_one" >/dev/null && ok || fail "warp one run"
if command -v parallel >/dev/null; then
  parallel --halt now,fail=1 "${warp[@]}" --shard {}/3 --out "$work/warp_part_{}" ::: 1 2 3 \
    >/dev/null && ok || fail "warp parts with GNU parallel"
else
  for k in 1 2 3; do "${warp[@]}" --shard "$k/3" --out "$work/warp_part_$k" >/dev/null; done
fi
"$tools/mien-eval" warp -q --merge "$work/warp_part_3" --merge "$work/warp_part_1" \
  --merge "$work/warp_part_2" --out "$work/warp_merged" >/dev/null && ok || fail "warp merge"
for f in report.json cases.csv summary.csv sheet.png mu.png mu.svg; do
  cmp "$work/warp_one/$f" "$work/warp_merged/$f" && ok || fail "merged $f differs from one run's"
done
check "a warp part missing" 1 "part 2 of 3 is not given" -- "$tools/mien-eval" warp \
  --merge "$work/warp_part_1" --merge "$work/warp_part_3" --out "$work/warp_x"
check "a warp part twice" 1 "again" -- "$tools/mien-eval" warp --merge "$work/warp_part_1" \
  --merge "$work/warp_part_2" --merge "$work/warp_part_2" --out "$work/warp_x"
finish
