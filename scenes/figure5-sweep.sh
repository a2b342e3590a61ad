#!/usr/bin/env bash
# Sabella 1988, Figure 5: the smoke for tau in {1,2,3} (rows) x gamma in {1,5,10} (columns),
# one labelled contact sheet made by `fieldray sweep`.
# Usage: scenes/figure5-sweep.sh [OUT.png] [SCENE.json]   (needs build/fieldray)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
"${FIELDRAY:-$here/../build/fieldray}" sweep "${2:-$here/smoke.json}" \
  --set-grid model.tau=1,2,3 --set-grid model.gamma=1,5,10 \
  --set image.width=256 --set image.height=256 -o "${1:-figure5.png}"
