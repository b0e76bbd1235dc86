#!/usr/bin/env bash
# Issue 14's figures, all measured in this one run (ratios compare programs measured side by side):
#  1. the whole `scarasim run --no-plots` of the 10 s free swing (configs/free_swing.yaml, 1001 rows)
#     against the bare-process floor: /bin/true and a static C++ program that only prints; wall medians
#     from bash and CPU time (perf stat's task-clock, when perf is installed);
#  2. the same run into a fresh folder and into one that holds the previous run's outputs, and the
#     rename of a file over an existing one against a rename into a free name (what the run does:
#     it removes its old outputs first, so that no rename replaces a file);
#  3. the free swing with 1e4 .. 1e7 rows (rate 1e3 .. 1e6 rows a second): wall time, CPU time and
#     peak RSS (/usr/bin/time), the cost of a row end to end (CPU and wall, the slope between the
#     smallest and the largest run), with sim.csv on disk and into /dev/null (a symbolic link).
# Usage: bench/scale.sh [BUILD_DIR] [--max-rate R] (default 1000000: 1e7 rows, 2.2 GB of sim.csv).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build" max_rate=1000000
while (($#)); do
  case "$1" in
    --max-rate) max_rate="$2"; shift 2 ;;
    *) build="$1"; shift ;;
  esac
done
bin="$build/scarasim"
work="$(mktemp -d "${TMPDIR:-/tmp}/scarasim-scale.XXXXXX")"
trap 'rm -rf "$work"' EXIT
source "$root/bench/median_ms.sh"
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", a / b}'; }
swing="$root/configs/free_swing.yaml"

printf '#include <cstdio>\nint main() { std::puts("hello"); }\n' >"$work/hello.cpp"
g++ -O2 -static "$work/hello.cpp" -o "$work/hello"
echo "== 1. whole process against the floor (medians of 41, interleaved rounds)"
t_true=() t_hello=() t_version=() t_run=()
for round in 1 2 3; do
  t_true+=("$(median_ms 41 /bin/true)")
  t_hello+=("$(median_ms 41 "$work/hello")")
  t_version+=("$(median_ms 41 "$bin" --version)")
  t_run+=("$(median_ms 41 "$bin" run "$swing" --no-plots -q -o "$work/swing")")
done
med3() { printf '%s\n' "$@" | sort -n | sed -n 2p; }
true_ms=$(med3 "${t_true[@]}") hello_ms=$(med3 "${t_hello[@]}") version_ms=$(med3 "${t_version[@]}") run_ms=$(med3 "${t_run[@]}")
echo "/bin/true $true_ms ms; static C++ hello $hello_ms ms; scarasim --version $version_ms ms; run --no-plots $run_ms ms"
echo "run / true $(ratio "$run_ms" "$true_ms")x; run / static hello $(ratio "$run_ms" "$hello_ms")x; --version / static hello $(ratio "$version_ms" "$hello_ms")x"
if command -v perf >/dev/null && perf stat -x, -e task-clock /bin/true >/dev/null 2>&1; then
  cpu() { perf stat -x, -r 41 -e task-clock "$@" 2>&1 >/dev/null | awk -F, '/task-clock/ {printf "%.2f", $1}'; }
  c_true=$(cpu /bin/true) c_hello=$(cpu "$work/hello") c_version=$(cpu "$bin" --version)
  c_run=$(cpu "$bin" run "$swing" --no-plots -q -o "$work/swing")
  echo "CPU (task-clock, means of 41): /bin/true $c_true ms; static hello $c_hello ms; --version $c_version ms; run $c_run ms"
  echo "CPU run / static hello $(ratio "$c_run" "$c_hello")x; CPU run / true $(ratio "$c_run" "$c_true")x"
else
  echo "perf not usable: CPU times skipped"
fi

echo "== 2. outputs replaced or new (41 pairs, interleaved)"
fresh=() again=()
"$bin" run "$swing" --no-plots -q -o "$work/again" >/dev/null
for ((i = 0; i < 42; i++)); do  # which of the pair goes first alternates
  for which in $( ((i % 2)) && echo "again fresh" || echo "fresh again"); do
    folder="$work/again"; [ "$which" = again ] || folder="$work/fresh$i"
    t0=$EPOCHREALTIME; "$bin" run "$swing" --no-plots -q -o "$folder" >/dev/null; t1=$EPOCHREALTIME
    if [ "$which" = again ]; then again+=($(( ${t1/./} - ${t0/./} ))); else fresh+=($(( ${t1/./} - ${t0/./} ))); fi
  done
done
median_of() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {m = NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2; printf "%.2f", m / 1000}'; }
echo "run into a new folder $(median_of "${fresh[@]}") ms; into the folder of the previous run $(median_of "${again[@]}") ms"
python3 - "$work" <<'PY'
# Writing a 1.6 KB summary under a temporary name and renaming it over the previous one, against
# unlinking the previous one first and renaming into the free name (what a run does). Each kind in a
# folder of its own (ext4's auto_da_alloc starts writing a file renamed over another at once; a later
# unlink of it then waits for that write), 300 rounds, interleaved; the median and 90th percentile of
# the whole replacement (unlink, write, rename).
import os, statistics, sys, time
times = {"over": [], "free": []}
data = b"x" * 1600
for kind in times:
    os.makedirs(os.path.join(sys.argv[1], kind))
    with open(os.path.join(sys.argv[1], kind, "summary.json"), "wb") as f: f.write(data)
for i in range(300):
    for kind in times:
        d = os.path.join(sys.argv[1], kind)
        target, tmp = os.path.join(d, "summary.json"), os.path.join(d, ".summary.json.%d.tmp" % i)
        t0 = time.perf_counter()
        if kind == "free": os.unlink(target)
        with open(tmp, "wb") as f: f.write(data)
        os.rename(tmp, target)
        times[kind].append(time.perf_counter() - t0)
q = {k: (1e6 * statistics.median(v), 1e6 * statistics.quantiles(v, n=10)[8]) for k, v in times.items()}
print("summary replaced by a rename over it: median %.0f us (p90 %.0f); unlinked first, renamed into the free name: median %.0f us (p90 %.0f)"
      % (q["over"] + q["free"]))
PY

echo "== 3. rows: the free swing with 1e4 .. 1e7 rows (10 s, rate R)"
printf '%-9s %-10s %-10s %-9s %-9s %-10s %s\n' rows target wall_s cpu_s rss_MB sim.csv us_cpu/row
declare -A wall cpu
for rate in 1000 10000 100000 1000000; do
  ((rate <= max_rate)) || continue
  rows=$((10 * rate + 1))
  sed "s/^  rate: 100$/  rate: $rate/" "$swing" >"$work/swing$rate.yaml"
  for target in disk null; do
    out="$work/r$rate-$target"
    mkdir -p "$out"
    [ "$target" = disk ] || ln -sf /dev/null "$out/sim.csv"
    repeats=3; ((rate < 1000000)) || repeats=1
    best=""
    for ((k = 0; k < repeats; k++)); do
      # CPU from perf stat when it works (ms resolution), else /usr/bin/time's user + sys (10 ms).
      if command -v perf >/dev/null && perf stat -x, -e task-clock /bin/true >/dev/null 2>&1; then
        perf stat -x, -o "$work/cpu" -e task-clock /usr/bin/time -f "%e %U %S %M" -o "$work/time" \
          "$bin" run "$work/swing$rate.yaml" --no-plots -q -o "$out"
        read -r e u s m <"$work/time"
        c=$(awk -F, '/task-clock/ {printf "%.4f", $1 / 1000}' "$work/cpu")
      else
        /usr/bin/time -f "%e %U %S %M" -o "$work/time" "$bin" run "$work/swing$rate.yaml" --no-plots -q -o "$out"
        read -r e u s m <"$work/time"
        c=$(awk -v u="$u" -v s="$s" 'BEGIN {print u + s}')
      fi
      line="$e $c $m"
      # the median by wall time of the repeats
      best+="$line"$'\n'
    done
    read -r e c m <<<"$(printf '%s' "$best" | sort -n | sed -n "$(( (repeats + 1) / 2 ))p")"
    size=$([ "$target" = disk ] && stat -c %s "$out/sim.csv" || echo 0)
    wall[$rate-$target]=$e cpu[$rate-$target]=$c
    printf '%-9s %-10s %-10s %-9s %-9s %-10s %s\n' "$rows" "$target" "$e" "$c" "$(awk -v m="$m" 'BEGIN {printf "%.1f", m / 1024}')" \
      "$(awk -v b="$size" 'BEGIN {printf "%.0f MB", b / 1e6}')" "$(awk -v c="$c" -v r="$rows" 'BEGIN {printf "%.3f", 1e6 * c / r}')"
    [ "$target" = null ] || rm -f "$out/sim.csv"
  done
done
hi=$max_rate; ((hi <= 1000000)) || hi=1000000
if ((hi > 1000)); then
  for target in disk null; do
    awk -v w1="${wall[1000-$target]}" -v w2="${wall[$hi-$target]}" -v c1="${cpu[1000-$target]}" -v c2="${cpu[$hi-$target]}" \
        -v r1=10001 -v r2=$((10 * hi + 1)) -v t="$target" \
        'BEGIN {printf "a row end to end (slope from %d to %d rows, sim.csv on %s): %.3f us of CPU, %.3f us of wall time\n", r1, r2, t, 1e6 * (c2 - c1) / (r2 - r1), 1e6 * (w2 - w1) / (r2 - r1)}'
  done
fi
echo "load average while measuring: $(cut -d' ' -f1-3 /proc/loadavg)"
