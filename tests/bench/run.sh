#!/usr/bin/env bash
# Performance figures of the README, in one run on this machine:
#  1. whole-process time of `fieldray render` and of OpenVDB's `vdb_render` on smoke.vdb,
#     512x512, step 1 voxel, the same perspective camera (Debian libopenvdb-tools);
#  2. build/tests/fieldray_bench: in-process render time beside a bare dense loop, thread
#     scaling, time against pixel count, and the paper's 64x64x400 workload;
#  3. load once (issue #10): 20 animation frames and a 3x3 sweep of a 256^3 float32 raw field
#     at 64^2 against one frame;
#  4. a sparse 300-blob cloud against vdb_render (issue #11);
#  5. convert of a 512^3 float32 volume;
#  6. 20 renders of one loaded 256^3 field from Python against 20 CLI processes (issue #14);
#  7. process start and small renders against `oiiotool --version` (issue #16);
#  8. `fieldray color` of the smoke render's property image against the render (issue #41).
# Usage: tests/bench/run.sh   (after cmake/bootstrap.sh)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
data=$root/../shared/data/vdb/smoke.vdb
[[ -f $data ]] || { echo "run.sh: $data not found" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

source "$root/tests/bench/best.sh"

smoke_scene "$tmp/smoke.json" "$data"
fr=$(best 5 "$root/build/fieldray" render "$tmp/smoke.json" -q -o "$tmp/fr.exr")
vr=$(best 5 vdb_render "$data" "$tmp/vr.exr" -res 512x512 -translate -7.381,40.476,232.0 \
  -lookat -7.381,40.476,0.476 -fov 40 -step 1)
load=$(best 5 "$root/build/fieldray" --version)
printf 'whole process, smoke 512^2 step 1 (best of 5):\n'
printf '  vdb_render            %6.3f s\n' "$vr"
printf '  fieldray render       %6.3f s   (vdb_render / fieldray = %.1f)\n' "$fr" "$(echo "$vr / $fr" | bc -l)"
printf '  fieldray --version    %6.3f s   (process start: loading libOpenImageIO and its libraries)\n' "$load"
printf '  render minus start    %6.3f s   (vdb_render / that = %.1f)\n\n' "$(echo "$fr - $load" | bc -l)" \
  "$(echo "$vr / ($fr - $load)" | bc -l)"
# Issue #41: `fieldray color` re-maps the render's property image: a fraction of its time.
col=$(best 5 "$root/build/fieldray" color "$tmp/fr.exr" -q -o "$tmp/fr-color.png")
pngr=$(best 5 "$root/build/fieldray" render "$tmp/smoke.json" -q -o "$tmp/fr.png")
printf 'fieldray color, smoke 512^2 property image to PNG (best of 5):\n'
printf '  render to .exr        %6.3f s\n' "$fr"
printf '  render to .png        %6.3f s\n' "$pngr"
printf '  color .exr to .png    %6.3f s   (color / render to .png = %.2f)\n\n' "$col" \
  "$(echo "$col / $pngr" | bc -l)"
"$root/build/tests/fieldray_bench" "$data"

# Issue #10: the data is loaded once for all frames of an animation and all tiles of a sweep.
"$root/build/tests/fieldray_bench" --write-volume "$tmp/v256.raw" 256
cat > "$tmp/v256.json" <<JSON
{"field": {"type": "raw", "file": "v256.raw", "dims": [256, 256, 256], "dtype": "float32"},
 "image": {"width": 64, "height": 64}, "model": {"tau": 2, "gamma": 2, "step": 1},
 "animation": {"frames": 20, "orbit": {"axis": [0, 1, 0], "degrees": 90},
               "keys": {"model.tau": [[0, 1], [19, 4]], "field.range": [[0, [0, 1]], [19, [0, 0.5]]]}}}
JSON
one=$(best 5 "$root/build/fieldray" render "$tmp/v256.json" --frames 0 -q -o "$tmp/f.exr")
all=$(best 5 "$root/build/fieldray" render "$tmp/v256.json" -q -o "$tmp/f.exr")
sweep=$(best 5 "$root/build/fieldray" sweep "$tmp/v256.json" --set-grid model.tau=1,2,3 \
  --set-grid model.gamma=1,2,5 -o "$tmp/sheet.png")
printf '\nload once, 256^3 float32 raw (64 MiB) at 64^2 (best of 5):\n'
printf '  one frame             %6.3f s\n' "$one"
printf '  20 frames             %6.3f s   (%.2f x one frame)\n' "$all" "$(echo "$all / $one" | bc -l)"
printf '  3x3 sweep             %6.3f s   (%.2f x one frame)\n' "$sweep" "$(echo "$sweep / $one" | bc -l)"

# Issue #11: a sparse cloud, 300 blobs of 32^3 scattered through [0, 2048)^3 (5.1 M active
# voxels in a box of 8.5e9): whole-process time and peak memory against vdb_render on the
# same view (absorption only, step 1 voxel, no cutoff), and the agreement of their alpha.
"$root/build/tests/fieldray_bench" --write-blobs "$tmp/blobs.vdb"
blobs_scene "$tmp/blobs.json"
peak() {  # "seconds peak-MiB" of one run of "$@"
  /usr/bin/time -f '%e %M' -o "$tmp/peak.txt" "$@" >/dev/null 2>&1
  awk '{printf "%.2f s, %.0f MiB", $1, $2 / 1024}' "$tmp/peak.txt"
}
printf '\nsparse cloud, 512^2 (one run each):\n'
printf '  fieldray render       %s\n' "$(peak "$root/build/fieldray" render "$tmp/blobs.json" -o "$tmp/fr.exr")"
printf '  vdb_render            %s\n' "$(peak vdb_render "$tmp/blobs.vdb" "$tmp/vr.exr" -res 512x512 \
  -translate 1024,1024,4124 -lookat 1024,1024,1024 -fov 40 -step 1 -absorb 0.1,0.1,0.1 \
  -scatter 0,0,0 -cutoff 0)"
printf '  fieldray --version    %s   (process start)\n' "$(peak "$root/build/fieldray" --version)"
"$root/build/fieldray" render "$tmp/blobs.json" -o "$tmp/fr.exr" --stats 2>&1 | sed 's/^/  /'
"$root/build/tests/fieldray_bench" --compare-alpha "$tmp/fr.exr" "$tmp/vr.exr"

# Issue #5: converting a 512^3 float32 volume (512 MiB) to VDB: input MB/s and peak memory.
"$root/build/tests/fieldray_bench" --write-volume "$tmp/v512.raw" 512
cat > "$tmp/v512.json" <<JSON
{"field": {"type": "raw", "file": "v512.raw", "dims": [512, 512, 512], "dtype": "float32"}}
JSON
/usr/bin/time -f '%e %M' -o "$tmp/time.txt" "$root/build/fieldray" convert "$tmp/v512.json" "$tmp/v512.vdb" > "$tmp/convert.txt"
read -r secs kib < "$tmp/time.txt"
printf '\nconvert 512^3 float32 (512 MiB): %.2f s, %.0f MB/s of input, peak memory %.0f MiB\n' "$secs" \
  "$(echo "512 * 1.048576 / $secs" | bc -l)" "$(echo "$kib / 1024" | bc -l)"
cat "$tmp/convert.txt"

# Issue #14: one loaded field rendered 20 times from Python against 20 CLI processes.
printf '\n'
PYTHONPATH="$root/build/python" /usr/bin/python3 "$root/tests/bench/python_bench.py" "$root/build/fieldray"

# Issue #16: process start. OpenImageIO is opened only by commands that write or read a format
# other than PNG (the image module), OpenVDB only by commands that read or write a VDB (the VDB
# module); `oiiotool --version` and `vdb_print -version` are the costs of loading them, the peers.
fr() { "$root/build/fieldray" "$@"; }
scene=$root/scenes/two-charges.json
small=(--set image.width=64 --set image.height=64)
printf '\nprocess start and small renders (best of 5, whole process):\n'
printf '  oiiotool --version          %6.3f s   (loading OpenImageIO and its libraries)\n' "$(best 5 oiiotool --version)"
printf '  vdb_print -version          %6.3f s   (loading OpenVDB)\n' "$(best 5 vdb_print -version)"
printf '  fieldray --version          %6.3f s\n' "$(best 5 fr --version)"
printf '  fieldray info sphere.vdb    %6.3f s   (opens the VDB module)\n' "$(best 5 fr info "$root/../shared/data/vdb/sphere.vdb")"
printf '  fieldray info two-charges   %6.3f s\n' "$(best 5 fr info "$scene")"
printf '  render two-charges 64^2 PNG %6.3f s\n' "$(best 5 fr render "$scene" "${small[@]}" -q -o "$tmp/s.png")"
printf '  render two-charges 64^2 EXR %6.3f s   (OpenEXR in the core: no module)\n' "$(best 5 fr render "$scene" "${small[@]}" -q -o "$tmp/s.exr")"
printf '  render two-charges 512^2 PNG%6.3f s   (the Quick start)\n' "$(best 5 fr render "$scene" -q -o "$tmp/q.png")"
