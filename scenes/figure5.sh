#!/usr/bin/env bash
# Sabella 1988, Figure 5: the smoke rendered for tau in {1,2,3} (rows) x gamma in {1,5,10}
# (columns), laid out as one labelled sheet with oiiotool.
# Usage: scenes/figure5.sh [OUT.png] [SCENE.json]   (run from anywhere; needs build/fieldray)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-figure5.png}
scene=${2:-$here/smoke.json}
fieldray=${FIELDRAY:-$here/../build/fieldray}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
tiles=()
for tau in 1 2 3; do
  for gamma in 1 5 10; do
    tile="$tmp/t${tau}_g${gamma}.png"
    "$fieldray" render "$scene" -q -o "$tile" --set model.tau=$tau --set model.gamma=$gamma \
      --set image.width=256 --set image.height=256
    if [[ -f $font ]]; then
      oiiotool "$tile" --text:x=8:y=24:size=18:color=1,1,1:font="$font" "tau=$tau  gamma=$gamma" -o "$tile"
    fi
    tiles+=("$tile")
  done
done
oiiotool "${tiles[@]}" --mosaic:pad=4 3x3 -o "$out"
echo "wrote $out"
