#!/usr/bin/env bash
# Issue 14's whole-process figure: `scarasim run configs/free_swing.yaml --no-plots` (10 s, 1001 rows)
# against the bare-process floor, /bin/true and a static C++ program that only prints, and where the
# difference goes, all measured in this one run: bench/process_cost starts the commands round-robin
# (each sees the same machine load) and reports per command the median CPU time of the process (the
# kernel's task clock: exec, page faults, the program, exit), its page faults and its wall time.
# The steps between the commands split the run:
#   static hello          the floor: exec, libc start-up, one write, exit
#   scarasim fk 10 20     + a 4 MB executable's start-up: libstdc++'s locale and streams, CLI11, a report
#   scarasim check TASK   + reading and checking the task file (yaml-cpp)
#   run, 1 row a second   + the output folder, the simulation (CVODE: the same 3 7xx steps), summary.json
#   run                   + 990 more rows: their figures, the shortest round-trip numbers, 220 KB written
# Usage: bench/process_floor.sh [BUILD_DIR] [N]   (N runs of each, default 200)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}" n="${2:-200}"
work="$(mktemp -d "${TMPDIR:-/tmp}/scarasim-floor.XXXXXX")"
trap 'rm -rf "$work"' EXIT
# A copy, as an installed executable is: the page cache of a file the linker wrote holds small pages,
# that of a copy (or of a file read from disk) large ones, and a process of the same bytes takes ~0.5 ms
# and 5 page faults more from the linker's file on this machine.
cp "$build/scarasim" "$work/scarasim"
bin="$work/scarasim"

cost="$build/bench/process_cost"
[ -x "$cost" ] || { g++ -O2 -std=c++17 "$root/bench/process_cost.cpp" -o "$work/process_cost"; cost="$work/process_cost"; }
printf '#include <cstdio>\nint main() { std::puts("hello"); }\n' >"$work/hello.cpp"
g++ -O2 -static "$work/hello.cpp" -o "$work/hello"
swing="$root/configs/free_swing.yaml"
sed 's/^  rate: 100$/  rate: 1/' "$swing" >"$work/swing_1hz.yaml"
grep -q '^  rate: 1$' "$work/swing_1hz.yaml" || { echo "process_floor.sh: configs/free_swing.yaml has no 'rate: 100'" >&2; exit 1; }

"$cost" "$n" /bin/true :: "$work/hello" :: "$bin" --version :: "$bin" fk 10 20 :: "$bin" check "$swing" :: \
  "$bin" run "$work/swing_1hz.yaml" --no-plots -q -o "$work/slow" :: "$bin" run "$swing" --no-plots -q -o "$work/swing" |
  tee "$work/cost"
awk -v n="$n" '
  { cpu[NR] = $1; faults[NR] = $4; wall[NR] = $5 }
  END {
    printf "\nmedians of %d runs each (CPU ms, page faults):\n", n
    printf "  /bin/true %.2f (%d); static hello %.2f (%d)\n", cpu[1], faults[1], cpu[2], faults[2]
    printf "  scarasim --version %.2f (%d), fk %.2f (%d)\n", cpu[3], faults[3], cpu[4], faults[4]
    printf "  steps: start-up over the static floor %.2f | task file %.2f | folder + simulation + summary %.2f | 990 rows %.2f\n",
           cpu[4] - cpu[2], cpu[5] - cpu[4], cpu[6] - cpu[5], cpu[7] - cpu[6]
    printf "  run --no-plots %.2f ms CPU (%d faults), %.2f ms wall\n", cpu[7], faults[7], wall[7]
    printf "  ratio to /bin/true %.2fx, to the static print-only program %.2fx (CPU); wall %.2fx, %.2fx\n",
           cpu[7] / cpu[1], cpu[7] / cpu[2], wall[7] / wall[1], wall[7] / wall[2]
  }' "$work/cost"
if [ -x "$build/bench/bench_kernels" ]; then
  "$build/bench/bench_kernels" --benchmark_filter='SimulateFreeSwing10s$' --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true 2>/dev/null | awk '/_median/ {print "  the simulation in-process (bench_kernels, warm, median CPU): " $4 " " $5}'
fi
echo "load average while measuring: $(cut -d' ' -f1-3 /proc/loadavg)"
