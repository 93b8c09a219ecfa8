#!/usr/bin/env bash
# Remakes docs/demo_sheet.jpg, the README's first picture: the Figure 4 sheet of the demo's
# neutral face (data/samples/london_010_neutral.jpg) with the shipped default models, 960 px wide.
# Run it whenever the models, the expressions or the portraits change; the unit test
# ReadmeFigure.IsTheCurrentOutput fails until it is.
# usage: scripts/readme_figure.sh [TOOLS_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
tools=${1:-$root/build/tools}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
"$tools/mien-portrait" --quiet --out "$scratch" --figure "$root/docs/demo_sheet.jpg" \
  --figure-width 960 "$root/data/samples/london_010_neutral.jpg"
echo "wrote $root/docs/demo_sheet.jpg" >&2
