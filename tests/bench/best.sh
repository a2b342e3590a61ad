# Sourced by the bench scripts: best RUNS CMD... prints the best wall time of RUNS runs of CMD,
# in seconds (output discarded).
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
