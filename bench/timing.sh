#!/usr/bin/env bash
# End-to-end timings, each the median of repeated runs, all measured in this one run so that ratios
# compare like with like on a shared, noisy machine. Usage: bench/timing.sh [BUILD_DIR]
# Needs python3-scipy for the scipy comparison (skipped without it).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build}/scarasim"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

source "$root/bench/median_ms.sh"

echo "== process floor on this machine"
floor=$(median_ms 41 /bin/true)
startup=$(median_ms 41 "$bin" --version)
echo "/bin/true: median $floor ms; scarasim --version: median $startup ms"

echo "== free swing, 10 s at rtol 1e-10, 1001 rows (configs/free_swing.yaml), whole process, no plots"
swing=$(median_ms 41 "$bin" run "$root/configs/free_swing.yaml" --no-plots -q -o "$work/swing")
"$bin" run "$root/configs/free_swing.yaml" --no-plots -q -o "$work/swing"
grep -E '"(steps|rhs_evaluations|energy_drift|simulation_wall_time)"' "$work/swing/summary.json" | tr -d ' ,'
echo "scarasim run --no-plots: median $swing ms ($(awk -v a="$swing" -v b="$floor" 'BEGIN {printf "%.1f", a/b}')x /bin/true)"
if /usr/bin/python3 -c 'import scipy' 2>/dev/null; then
  py_process=$(median_ms 5 /usr/bin/python3 "$root/bench/free_swing_scipy.py" --repeats 1)
  /usr/bin/python3 "$root/bench/free_swing_scipy.py" --scarasim "$work/swing/sim.csv" --repeats 11 | tee "$work/scipy.json"
  odeint=$(/usr/bin/python3 -c "import json; print('%.2f' % (1000 * json.load(open('$work/scipy.json'))['odeint_wall_time_median_s']))")
  echo "python + scipy odeint: integration alone median $odeint ms, whole process median $py_process ms"
  awk -v a="$swing" -v b="$odeint" -v c="$py_process" 'BEGIN {printf "ratio: odeint integration / scarasim process %.1f, python process / scarasim process %.1f\n", b/a, c/a}'
else
  echo "python3-scipy not installed: scipy comparison skipped"
fi

echo "== full run with all PNGs (configs/demo.yaml)"
full=$(median_ms 7 "$bin" run "$root/configs/demo.yaml" -q -o "$work/demo")
noplots=$(median_ms 7 "$bin" run "$root/configs/demo.yaml" --no-plots -q -o "$work/demo2")
echo "with plots: median $full ms; without: median $noplots ms"

echo "== batch: 1000 tasks (payload 0-6 kg x 25 speeds), no plots"
/usr/bin/python3 "$root/bench/make_sweep.py" "$work/sweep" 1000 >/dev/null
for j in 1 2; do
  ms=$(median_ms 3 "$bin" batch "$work"/sweep/*.yaml -j $j -o "$work/batch$j")
  ok=$(grep -c ',ok,' "$work/batch$j/batch.csv" || true)
  echo "-j $j: median $ms ms, $ok of 1000 ok"
done
