#!/usr/bin/env bash
# The main job on a fresh machine: installs what is missing, builds, and runs the toolkit on
# data/samples/ with the shipped default models, into out/.
# Until the portrait stage lands (issue 4) the main job is the landmark stage: mien-asm-fit finds
# the 68 landmarks of every sample face and draws them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
build=${MIEN_BUILD_DIR:-$root/build}
out="$root/out"
mkdir -p "$out"
"$build/tools/mien-asm-fit" --model "$root/models/asm_helen68.yml" --out "$out/landmarks" --overlay \
  --list "$root/data/samples"
echo "demo: landmarks and overlays of data/samples/ are in $out/landmarks/" >&2
