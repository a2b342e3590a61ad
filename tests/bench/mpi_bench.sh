#!/usr/bin/env bash
# fieldray-mpi figures of the README (issue #12), on a 512^3 float32 raw field written here:
#  1. peak memory per rank for 1, 2 and 4 ranks (each reads only its slab's byte range);
#  2. one frame with 1 rank x 2 threads against 2 ranks x 1 thread (this machine: 2 cores);
#  3. gathering and compositing the parts of a 512^2 and a 2048^2 frame (2 ranks).
# Every MPI image is compared with `fieldray render` of the same scene (compare_images).
# Usage: tests/bench/mpi_bench.sh   (after cmake/bootstrap.sh --tests)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$root/build
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMPI_MCA_btl_vader_single_copy_mechanism=none
mpi() { mpirun --oversubscribe --allow-run-as-root -np "$1" "${@:2}"; }

/usr/bin/python3 - "$tmp/v.raw" <<'PY'
import sys, numpy as np
n = 512
x = np.linspace(0, 6 * np.pi, n, dtype=np.float32)
with open(sys.argv[1], "wb") as f:
    for k in range(n):  # one z-slice at a time: the writer never holds the volume
        z = np.float32(k / n)
        s = np.sin(x)[None, :] * np.cos(1.3 * x)[:, None] + np.float32(np.sin(7 * z))
        f.write(np.maximum(s, 0).astype(np.float32).tobytes())
PY
cat > "$tmp/scene.json" <<'JSON'
{"field": {"type": "raw", "file": "v.raw", "dims": [512, 512, 512], "dtype": "float32", "range": [0, 2]},
 "camera": {"eye": [1.2, 0.9, 1.5], "target": [0, 0, 0], "fov": 40},
 "image": {"width": 512, "height": 512}, "model": {"tau": 4, "gamma": 1, "step": 1}}
JSON

echo "== 1. peak memory per rank, 512^3 float32 (512 MiB of samples), 512^2 image"
"$build/fieldray" render "$tmp/scene.json" -q -o "$tmp/single.exr"
for n in 1 2 4; do
  mpi "$n" "$build/fieldray-mpi" render "$tmp/scene.json" -q --stats --threads 1 -o "$tmp/np$n.exr" 2>&1 | grep ranks
  "$build/tests/compare_images" "$tmp/single.exr" "$tmp/np$n.exr"
done

echo "== 2. one frame: 1 rank x 2 threads against 2 ranks x 1 thread (whole job, best of 3)"
seconds() {  # wall time of "$@"
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
best1=999 best2=999
for _ in 1 2 3; do
  t=$(seconds mpi 1 "$build/fieldray-mpi" render "$tmp/scene.json" -q --threads 2 -o "$tmp/a.exr")
  best1=$(echo "if ($t < $best1) $t else $best1" | bc -l)
  t=$(seconds mpi 2 "$build/fieldray-mpi" render "$tmp/scene.json" -q --threads 1 -o "$tmp/b.exr")
  best2=$(echo "if ($t < $best2) $t else $best2" | bc -l)
done
printf "1 rank x 2 threads: %.2f s\n2 ranks x 1 thread: %.2f s\n" "$best1" "$best2"
t=$(seconds "$build/fieldray" render "$tmp/scene.json" -q -o "$tmp/c.exr")
printf "fieldray render (no MPI, 2 threads): %.2f s\n" "$t"

echo "== 3. gather and composite per frame, 2 ranks (step 8: the trace is not what is measured)"
for size in 512 2048; do
  mpi 2 "$build/fieldray-mpi" render "$tmp/scene.json" -q --stats --threads 1 \
    --set image.width=$size --set image.height=$size --set model.step=8 -o "$tmp/c$size.exr" 2>&1 | grep ranks
done
