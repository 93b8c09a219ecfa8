#!/usr/bin/env bash
# The main job on a fresh machine: installs what is missing, builds, and makes expression
# portraits of every photo in data/samples/ with the shipped default models (models/asm_helen68.yml,
# models/fap_default.yml), into out/<stem>/: neutral and expression photos and landmarks, their
# portraits, and sheet.png laid out as the paper's Figure 4.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
build=${MIEN_BUILD_DIR:-$root/build}
out="$root/out"
mkdir -p "$out"
shopt -s nullglob
inputs=("$root"/data/samples/*.png "$root"/data/samples/*.jpg)
"$build/tools/mien-portrait" --out "$out" --expressions happy,sad,surprised "${inputs[@]}"
echo "demo: portraits are in $out/: open $out/london_010_neutral/sheet.png (a neutral face, the" \
  "method's input) and $out/astronaut/sheet.png (a face that already smiles)" >&2
