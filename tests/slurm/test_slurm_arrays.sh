#!/usr/bin/env bash
# scripts/slurm_submit.sh against a real Slurm (scripts/slurm_local.sh: a single-node cluster on this
# machine): a 0-based, a 1-based and a stepped array run a sweep, each from another working folder, and
# each merged batch.csv must be the bytes of the unsharded batch's. Exit 77 (skipped) without Slurm or
# root. Usage: tests/slurm/test_slurm_arrays.sh BUILD_DIR
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
skip() { echo "SKIPPED: $*"; exit 77; }
for c in slurmctld slurmd sbatch squeue munged; do
  command -v "$c" >/dev/null || [ -x "/usr/sbin/$c" ] || skip "$c is not installed (Debian: slurmctld slurmd slurm-client munge; scripts/setup.sh installs them)"
done
[ "$(id -u)" -eq 0 ] || command -v sudo >/dev/null || skip "not root: the local cluster's daemons run as root"

# One test at a time on this machine: a cluster listens on fixed ports.
exec 9>/tmp/scarasim-slurm-test.lock
flock -w 300 9 || { echo "another Slurm test holds /tmp/scarasim-slurm-test.lock"; exit 1; }

export SLURM_LOCAL_DIR="${SLURM_LOCAL_DIR:-/tmp/scarasim-slurm}"
started=0
if ! SLURM_CONF="$SLURM_LOCAL_DIR/slurm.conf" "$root/scripts/slurm_local.sh" status 2>/dev/null; then
  eval "$("$root/scripts/slurm_local.sh" start)"
  started=1
fi
export SLURM_CONF="$SLURM_LOCAL_DIR/slurm.conf"
work="$(mktemp -d /tmp/scarasim-slurm-test.XXXXXX)"
cleanup() {
  [ "$started" -eq 0 ] || "$root/scripts/slurm_local.sh" stop || true
  [ "${keep:-0}" -eq 1 ] || rm -rf "$work"
}
trap cleanup EXIT

# A sweep of 10 short tasks and a plain task: 11 in all.
cat >"$work/sweep.yaml" <<'YAML'
name: arm
start: {xy: [0.4, 0.0], elbow: righty}
motion:
  - {type: line, to: [0.3, 0.3], speed: 0.5, accel: 2.0}
simulate: {controller: computed_torque, gains: {kp: [400, 400], kd: [40, 40]}, rate: 100}
sweep:
  robot.payload: [0, 3]
  motion[0].speed: {from: 0.2, to: 1.0, steps: 5}
YAML
cat >"$work/rest.yaml" <<'YAML'
name: rest
start: {q: [0, 90]}
simulate: {controller: none, duration: 0.05, rate: 100}
YAML
"$build/scarasim" batch "$work/sweep.yaml" "$work/rest.yaml" -o "$work/whole" >/dev/null

export SCARASIM="$build/scarasim"
declare -A job
for array in 0-3 1-4 2-11:3 5-5; do
  out="$work/out-${array//[:]/_}"
  # From the tasks' folder (not the repository), with relative task paths: the manifest makes them absolute.
  submitted="$(cd "$work" && "$root/scripts/slurm_submit.sh" --array "$array" -o "$out" --time=00:05:00 sweep.yaml rest.yaml)"
  job[$array]="$(tail -n1 <<<"$submitted")"
  [[ "${job[$array]}" =~ ^[0-9]+$ ]] || { echo "FAIL: the last line is not a job id: $submitted"; exit 1; }
done
deadline=$((SECONDS + 90))
for array in "${!job[@]}"; do
  while [ -n "$(squeue -h -j "${job[$array]}" 2>/dev/null)" ]; do
    ((SECONDS < deadline)) || { echo "FAIL: merge job ${job[$array]} of --array $array still queued after 90 s"; squeue; keep=1; exit 1; }
    sleep 0.5
  done
done
status=0
for array in 0-3 1-4 2-11:3 5-5; do
  out="$work/out-${array//[:]/_}"
  if [ ! -f "$out/batch.csv" ]; then
    echo "FAIL: --array $array: no merged batch.csv"; cat "$out"/slurm-*.out 2>/dev/null | tail -20; status=1; keep=1; continue
  fi
  # The same rows, but the file column: the manifest names the files by absolute path as the whole run did.
  if cmp -s "$out/batch.csv" "$work/whole/batch.csv"; then
    shards=$(ls "$out"/batch.*-of-*.csv | wc -l)
    echo "ok: --array $array: $shards shards merged, batch.csv equals the unsharded run's"
  else
    echo "FAIL: --array $array: merged batch.csv differs from the unsharded run's"; diff "$out/batch.csv" "$work/whole/batch.csv" | head; status=1; keep=1
  fi
done
exit "$status"
