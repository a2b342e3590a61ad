#!/usr/bin/env bash
# Sabella 1988, Figure 5: the smoke for tau in {1,20,200} (rows) x gamma in {1,2,5} (columns),
# one labelled contact sheet made by `fieldray sweep`, intensity only (grey, each tile scaled to
# its own 99.5th percentile) as in the paper. Down the rows the smoke turns from glowing and
# see-through to an opaque surface (the ball's inner structure vanishes behind its front); across
# the columns gamma keeps only the densest parts (at gamma 5 the thin plume is gone).
# Usage: scenes/figure5-sweep.sh [OUT.png] [SCENE.json]   (needs build/fieldray)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
"${FIELDRAY:-$here/../build/fieldray}" sweep "${2:-$here/smoke.json}" \
  --set-grid model.tau=1,20,200 --set-grid model.gamma=1,2,5 \
  --set color.hue=0 --set color.saturation=0 \
  --set 'color.value={"property": "I", "percentile": [0, 99.5]}' \
  --set image.width=256 --set image.height=256 -o "${1:-figure5.png}"
