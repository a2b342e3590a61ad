# Sourced by the bench scripts: best RUNS CMD... prints the best wall time of RUNS runs of CMD,
# in seconds (output discarded); and the scenes two scripts share.
best() {
  local runs=$1 best=999
  shift
  for ((i = 0; i < runs; ++i)); do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s.%N)
    best=$(echo "$t1 - $t0" | bc -l | awk -v b="$best" '{print ($1 < b) ? $1 : b}')
  done
  echo "$best"
}

# smoke_scene FILE DATA: the benchmark scene of smoke.vdb (DATA), 512², step 1 voxel, the fitted
# camera at eye (0, 0, 2.2) looking at the extent's centre; in smoke.vdb's world units: centre
# (-7.381, 40.476, 0.476), longest side 105.24 (vdb_render's -translate and -lookat below).
smoke_scene() {
  cat > "$1" <<JSON
{"field": {"type": "vdb", "file": "$2", "grid": "density", "range": [0, 5.7]},
 "camera": {"projection": "perspective", "eye": [0, 0, 2.2], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
 "image": {"width": 512, "height": 512}, "model": {"tau": 2, "gamma": 5, "step": 1}}
JSON
}

# blobs_scene FILE: the sparse cloud (fieldray_bench --write-blobs blobs.vdb beside FILE), 512²,
# absorption-like (tau 0.1, gamma 1), step 1 voxel, world units.
blobs_scene() {
  cat > "$1" <<JSON
{"field": {"type": "vdb", "file": "blobs.vdb", "range": [0, 1]}, "fit": "none",
 "camera": {"projection": "perspective", "eye": [1024, 1024, 4124], "target": [1024, 1024, 1024], "up": [0, 1, 0], "fov": 40},
 "image": {"width": 512, "height": 512}, "model": {"tau": 0.1, "gamma": 1, "step": 1}}
JSON
}
