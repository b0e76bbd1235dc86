#!/usr/bin/env bash
# Example Slurm array job (kept for old scripts; scripts/slurm_submit.sh does all of this and merges):
#   sbatch --array=0-7 scripts/slurm_sweep.sh 'sweep/*.yaml' [DIR]
# Each element runs its share with `scarasim batch --shard i/N` into DIR (default results/), one folder
# shared by all shards (batch.<i>-of-<N>.csv each); then `scarasim batch --merge DIR` writes batch.csv.
# Any range and step: i = (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP + 1.
# The pattern is expanded in the folder sbatch was called from (SLURM_SUBMIT_DIR); prefer
# slurm_submit.sh, which fixes the task list once.
#SBATCH --job-name=scarasim-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
pattern="${1:-sweep/*.yaml}"
dir="${2:-results}"
id="${SLURM_ARRAY_TASK_ID:-0}"
min="${SLURM_ARRAY_TASK_MIN:-$id}"
step="${SLURM_ARRAY_TASK_STEP:-1}"
shards="${SLURM_ARRAY_TASK_COUNT:-1}"
index=$(( (id - min) / step + 1 ))
scarasim="${SCARASIM:-$SLURM_SUBMIT_DIR/build/scarasim}"
[ -x "$scarasim" ] || scarasim="$(command -v scarasim)"
# shellcheck disable=SC2086
exec "$scarasim" batch $pattern --shard "$index/$shards" -j "${SLURM_CPUS_PER_TASK:-2}" -o "$dir"
