#!/usr/bin/env bash
# Start-up A/B (README "Performance", issues #16 and #30): two fieldray binaries alternating, whole
# process, best of 7, with the peers that only load OpenVDB and OpenImageIO; smoke.vdb rows need
# ../shared/data. Usage:
#   tests/bench/ab_startup.sh OLD_FIELDRAY [NEW_FIELDRAY]   (NEW defaults to build/fieldray)
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
data=$root/../shared/data
old=$1
new=${2:-$root/build/fieldray}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$root/tests/bench/best.sh"
row() {
  local label=$1
  shift
  printf '%-32s old %6.3f  new %6.3f\n' "$label" "$(best 7 "$old" "$@")" "$(best 7 "$new" "$@")"
}
scene=$root/scenes/two-charges.json
printf '%-32s %6.3f   (loading OpenVDB)\n' "vdb_print -version" "$(best 7 vdb_print -version)"
printf '%-32s %6.3f\n' "vdb_print sphere.vdb" "$(best 7 vdb_print "$data/vdb/sphere.vdb")"
printf '%-32s %6.3f   (loading OpenImageIO)\n' "oiiotool --version" "$(best 7 oiiotool --version)"
row "--version" --version
row "info two-charges.json" info "$scene"
row "info ironProt.vtk" info "$data/dense/ironProt.vtk"
row "info sphere.vdb" info "$data/vdb/sphere.vdb"
row "render two-charges 64^2 PNG" render "$scene" --set image.width=64 --set image.height=64 \
  -q -o "$tmp/a.png"
row "render two-charges 512^2 PNG" render "$scene" -q -o "$tmp/q.png"
smoke=$tmp/smoke.json
smoke_scene "$smoke" "$data/vdb/smoke.vdb"
row "render smoke.vdb 16^2 EXR" render "$smoke" --set image.width=16 --set image.height=16 \
  -q -o "$tmp/s16.exr"
row "render smoke.vdb 512^2 EXR" render "$smoke" -q -o "$tmp/s512.exr"
# The render phase of smoke.json (render --stats), 7 alternating runs each.
for _ in 1 2 3 4 5 6 7; do
  for which in old new; do
    "${!which}" render "$root/scenes/smoke.json" -q --stats -o "$tmp/s.png" 2>&1 |
      sed -nE "s/.*render and colour ([0-9.]+) s.*/$which \1/p"
  done
done | sort -k1,1 -k2,2n | awk '{v[$1] = v[$1] " " $2} END {for (k in v) print "smoke render phase, sorted, " k ":" v[k]}'
