#!/usr/bin/env bash
# Remakes docs/styles.png: the demo's neutral face (data/samples/london_010_neutral.jpg) as given
# and in each --style of mien-stylize, cropped to the face, 400 px a tile.
# usage: scripts/styles_figure.sh [TOOLS_DIR]   (needs ImageMagick's convert for the layout)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
tools=${1:-$root/build/tools}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
face="$root/data/samples/london_010_neutral.jpg"
tiles=("$scratch/photo.png")
convert "$face" "$scratch/photo.png"
for style in soft portrait sketch; do
  "$tools/mien-stylize" --quiet --style "$style" "$face" "$scratch/$style.png"
  tiles+=("$scratch/$style.png")
done
labelled=()
for t in "${tiles[@]}"; do
  name=$(basename "$t" .png)
  convert "$t" -crop 560x640+232+150 +repage -resize 400x \
    -gravity north -splice 0x28 -pointsize 22 -annotate +0+2 "$name" "$t.tile.png"
  labelled+=("$t.tile.png")
done
convert "${labelled[@]}" +append "$root/docs/styles.png"
echo "wrote $root/docs/styles.png" >&2
