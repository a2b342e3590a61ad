#!/usr/bin/env bash
# Issue #30's figures, each a ratio of runs in this one script on this machine:
#  1. smoke.vdb 512^2, step 1 voxel, the camera of run.sh: the whole fieldray process writing
#     EXR (as vdb_render does) and PNG, against vdb_render (best of 7 interleaved rounds);
#  2. the sparse cloud (300 blobs of 32^3 in a 2048^3 box): time and peak memory against
#     vdb_render on the same view (best of 3).
# Usage: tests/bench/sparse_speed.sh   (after cmake/bootstrap.sh --tests)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
data=$root/../shared/data/vdb/smoke.vdb
[[ -f $data ]] || { echo "sparse_speed.sh: $data not found" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$root/tests/bench/best.sh"
fr=$root/build/fieldray

smoke_scene "$tmp/smoke.json" "$data"
# Interleaved rounds (vdb_render, then fieldray to EXR and to PNG), best of 7 each: this VM's
# speed swings for seconds at a time, and fieldray's 7 runs in a row last ~1.5 s against
# vdb_render's ~7 s, so runs in a row could all fall in a slow stretch that vdb_render's best
# escapes (3.16× and 4.64× in two runs minutes apart, at ceb2627).
lower() { awk -v a="$1" -v b="$2" 'BEGIN { print (a < b) ? a : b }'; }
exr=999 png=999 vr=999
for _ in 1 2 3 4 5 6 7; do
  vr=$(lower "$vr" "$(best 1 vdb_render "$data" "$tmp/vr.exr" -res 512x512 \
    -translate -7.381,40.476,232.0 -lookat -7.381,40.476,0.476 -fov 40 -step 1)")
  exr=$(lower "$exr" "$(best 1 "$fr" render "$tmp/smoke.json" -q -o "$tmp/fr.exr")")
  png=$(lower "$png" "$(best 1 "$fr" render "$tmp/smoke.json" -q -o "$tmp/fr.png")")
done
ratio() { echo "$1 / $2" | bc -l; }
printf 'smoke.vdb 512^2 step 1, whole process (best of 7 interleaved rounds):\n'
printf '  vdb_render (EXR)       %6.3f s\n' "$vr"
printf '  fieldray render EXR    %6.3f s   vdb_render / fieldray = %.2f\n' "$exr" "$(ratio "$vr" "$exr")"
printf '  fieldray render PNG    %6.3f s   EXR / PNG = %.2f\n' "$png" "$(ratio "$exr" "$png")"
"$fr" render "$tmp/smoke.json" -q -o "$tmp/fr.exr" --stats 2>&1 | sed 's/^/  /'

"$root/build/tests/fieldray_bench" --write-blobs "$tmp/blobs.vdb"
blobs_scene "$tmp/blobs.json"
peak() {  # the best "seconds peak-KiB" of 3 runs of "$@"
  for _ in 1 2 3; do
    /usr/bin/time -f '%e %M' -o "$tmp/peak.txt" "$@" >/dev/null 2>&1
    cat "$tmp/peak.txt"
  done | sort -n | head -1
}
read -r fs fk < <(peak "$fr" render "$tmp/blobs.json" -q -o "$tmp/fb.exr")
read -r vs vk < <(peak vdb_render "$tmp/blobs.vdb" "$tmp/vb.exr" -res 512x512 -translate 1024,1024,4124 \
  -lookat 1024,1024,1024 -fov 40 -step 1 -absorb 0.1,0.1,0.1 -scatter 0,0,0 -cutoff 0)
printf '\nsparse cloud 512^2, whole process (best of 3):\n'
printf '  vdb_render             %6.2f s %5.0f MiB\n' "$vs" "$(echo "$vk / 1024" | bc -l)"
printf '  fieldray render        %6.2f s %5.0f MiB   time / vdb_render = %.2f, memory / vdb_render = %.2f\n' \
  "$fs" "$(echo "$fk / 1024" | bc -l)" "$(ratio "$fs" "$vs")" "$(ratio "$fk" "$vk")"
"$fr" render "$tmp/blobs.json" -q -o "$tmp/fb.exr" --stats 2>&1 | sed 's/^/  /'
