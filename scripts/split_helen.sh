#!/usr/bin/env bash
# Writes the fixed train/test split of helen68/trainset the project measures on:
#   OUT/helen_train.txt and OUT/helen_test.txt (image paths, sorted; every 10th image is test).
# usage: scripts/split_helen.sh DATA_ROOT OUT_DIR
set -euo pipefail
data=${1:?usage: split_helen.sh DATA_ROOT OUT_DIR}
out=${2:?usage: split_helen.sh DATA_ROOT OUT_DIR}
dir=$(cd "$data/helen68/trainset" && pwd)
mkdir -p "$out"
find "$dir" -maxdepth 1 -name '*.jpg' | LC_ALL=C sort > "$out/.helen_all.txt"
awk 'NR % 10 != 1' "$out/.helen_all.txt" > "$out/helen_train.txt"
awk 'NR % 10 == 1' "$out/.helen_all.txt" > "$out/helen_test.txt"
rm -f "$out/.helen_all.txt"
echo "split_helen: $(wc -l < "$out/helen_train.txt") train, $(wc -l < "$out/helen_test.txt") test images in $out" >&2
