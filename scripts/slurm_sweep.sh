#!/usr/bin/env bash
# Example Slurm array job: a sweep of task files split into N shards, one per array element.
#   sbatch --array=1-8 scripts/slurm_sweep.sh 'sweep/*.yaml'
# Each element runs its share with `scarasim batch --shard i/N` into results/shard-i/ (with batch.csv).
#SBATCH --job-name=scarasim-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
set -euo pipefail
pattern="${1:-sweep/*.yaml}"
shards="${SLURM_ARRAY_TASK_COUNT:-1}"
index="${SLURM_ARRAY_TASK_ID:-1}"
# shellcheck disable=SC2086
exec build/scarasim batch $pattern --shard "$index/$shards" -j "${SLURM_CPUS_PER_TASK:-2}" -o "results/shard-$index"
