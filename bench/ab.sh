#!/usr/bin/env bash
# Before/after in one run: builds git revision REV in a temporary worktree and times it against the
# current build, interleaved, so that both see the same machine load.
# Usage: bench/ab.sh REV [BUILD_DIR]     e.g. bench/ab.sh 9691b08
# Kernels and the in-process free swing come from Google Benchmark (medians of 3 repetitions, three
# rounds); processes from bash's $EPOCHREALTIME (median of 31 runs, three rounds).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rev="${1:?usage: bench/ab.sh REV [BUILD_DIR]}"
new="${2:-$root/build}"
work="$(mktemp -d)"
trap 'git -C "$root" worktree remove --force "$work/old" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT

git -C "$root" worktree add -q --detach "$work/old" "$rev"
# The current benchmark file when it builds against the old library, else the revision's own.
cp "$root/bench/bench_kernels.cpp" "$root/bench/CMakeLists.txt" "$work/old/bench/"
configure() { cmake -S "$work/old" -B "$work/old/build" -DCMAKE_BUILD_TYPE=Release -DSCARASIM_BUILD_TESTS=OFF >/dev/null; }
configure
if ! cmake --build "$work/old/build" -j2 --target scarasim bench_kernels >/dev/null 2>&1; then
  git -C "$work/old" checkout -q -- bench
  configure
  cmake --build "$work/old/build" -j2 --target scarasim bench_kernels >/dev/null
fi
old="$work/old/build"
source "$root/bench/median_ms.sh"


kernels() {
  "$1/bench/bench_kernels" --benchmark_filter='ForwardKinematics|Jacobian$|InverseDynamics|ForwardDynamics|OdeRhs|Simulate|InverseKinematicsBothElbows$' \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>/dev/null |
    awk '/_median/ {sub("_median", "", $1); print $1, $2, $3}'
}

echo "== kernels, $rev -> working tree (ns unless marked)"
for round in 1 2 3; do
  paste <(kernels "$old") <(kernels "$new") |
    awk '{printf "%-45s %10s %-3s -> %10s %-3s  %.2fx\n", $1, $2, $3, $5, $6, $2 / $5}'
  echo
done

echo "== processes, medians of 31 (ms): $rev -> working tree"
swing=("run" "$root/configs/free_swing.yaml" "--no-plots" "-q" "-o" "$work/swing")
for round in 1 2 3; do
  floor=$(median_ms 31 /bin/true)
  v_old=$(median_ms 31 "$old/scarasim" --version)
  v_new=$(median_ms 31 "$new/scarasim" --version)
  s_old=$(median_ms 31 "$old/scarasim" "${swing[@]}")
  s_new=$(median_ms 31 "$new/scarasim" "${swing[@]}")
  echo "/bin/true $floor | --version $v_old -> $v_new | free swing run --no-plots $s_old -> $s_new" \
       "($(awk -v a="$s_old" -v b="$s_new" 'BEGIN {printf "%.2f", a / b}')x)"
done
# CPU time of the whole process (task clock: exec, page faults, the program, exit), page faults and wall
# time, medians of 150 runs of each command started round-robin (bench/process_cost.cpp), with the
# bare-process floor beside them: /bin/true and a static C++ program that only prints.
g++ -O2 -std=c++17 "$root/bench/process_cost.cpp" -o "$work/process_cost"
printf '#include <cstdio>\nint main() { std::puts("hello"); }\n' >"$work/hello.cpp"
g++ -O2 -static "$work/hello.cpp" -o "$work/hello"
# Copies of both executables (bench/process_floor.sh: a file the linker wrote is slower to start).
cp "$old/scarasim" "$work/scarasim.old"
cp "$new/scarasim" "$work/scarasim.new"
echo "== whole processes, medians of 150 round-robin runs: cpu_ms q1 q3 faults wall_ms command (old = $rev)"
"$work/process_cost" 150 /bin/true :: "$work/hello" :: "$work/scarasim.old" --version :: "$work/scarasim.new" --version :: \
  "$work/scarasim.old" "${swing[@]}" :: "$work/scarasim.new" "${swing[@]}"
# perf stat (when present) times the process without bash's fork in the figure; it prints means.
if command -v perf >/dev/null && perf stat -r 1 /bin/true >/dev/null 2>&1; then
  perf_ms() { perf stat -r 40 "$@" 2>&1 >/dev/null | awk '/seconds time elapsed/ {printf "%.2f", $1 * 1000}'; }
  for round in 1 2 3; do
    echo "perf stat -r 40 (means, ms): /bin/true $(perf_ms /bin/true) | free swing $(perf_ms "$old/scarasim" "${swing[@]}")" \
         "-> $(perf_ms "$new/scarasim" "${swing[@]}")"
  done
fi
