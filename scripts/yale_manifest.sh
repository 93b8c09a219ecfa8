#!/usr/bin/env bash
# Writes a CSV manifest (image,subject,expression) of the Yale faces' expressions for
# mien-fap-learn: normal (neutral), happy, sad, surprised, sleepy, wink. Lighting and glasses
# variants are left out: they are not expressions.
# Usage: scripts/yale_manifest.sh YALE_DIR OUT.csv
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 YALE_DIR OUT.csv" >&2
  exit 2
fi
yale=$(cd "$1" && pwd)
out=$2
tmp=$(mktemp)
echo "image,subject,expression" >"$tmp"
for f in "$yale"/subject*_*.png; do
  name=$(basename "$f" .png)
  subject=${name%%_*}
  expression=${name#*_}
  case $expression in
    normal | happy | sad | surprised | sleepy | wink) echo "$f,$subject,$expression" >>"$tmp" ;;
  esac
done
mv "$tmp" "$out"
echo "wrote $out ($(($(wc -l <"$out") - 1)) images)"
