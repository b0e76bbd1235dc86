# Sourced by bench/timing.sh and bench/ab.sh.
# median_ms N command...: runs the command N times, prints the median wall time in ms. The clock is
# bash's own $EPOCHREALTIME (no process of its own), so a time is the command's fork, exec and run.
median_ms() {
  local n=$1; shift
  local times=()
  for ((i = 0; i < n; i++)); do
    local t0=$EPOCHREALTIME
    "$@" >/dev/null 2>&1 || true
    local t1=$EPOCHREALTIME
    times+=($(( ${t1/./} - ${t0/./} )))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {m=(NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2; printf "%.2f", m/1000}'
}
