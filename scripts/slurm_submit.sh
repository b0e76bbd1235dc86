#!/usr/bin/env bash
# Runs a batch of scarasim tasks (sweep files among them) as a Slurm array job, and merges the shards.
#
#   scripts/slurm_submit.sh --array A-B[:S] -o DIR [--resume] [sbatch options] [--] TASK...
#
# - The task list is fixed now, in DIR/manifest.txt (absolute paths, one a line), not globbed again
#   when each element starts.
# - The array --array=A-B[:S] has N = floor((B - A) / S) + 1 elements (any A >= 0, any step S >= 1);
#   the element with SLURM_ARRAY_TASK_ID = A + (i - 1) S runs `scarasim batch --shard i/N -o DIR` over
#   the manifest (from SLURM_ARRAY_TASK_ID, _MIN, _STEP and _COUNT), with -j SLURM_CPUS_PER_TASK. Every
#   path is absolute, so it works from any working folder; Slurm's logs go to DIR/slurm-<job>_<i>.out.
# - A job that depends on the whole array (afterany: it runs when a shard failed too, and then reports
#   which tasks are absent, exit 1) runs `scarasim batch --merge DIR`, which writes DIR/batch.csv.
# - The last line printed is the merge job's id (wait for it: `squeue -j ID`, `scontrol show job ID`).
#
# sbatch options (e.g. -p debug --time=00:30:00 --cpus-per-task=2) go to both jobs. The arguments after
# `--`, and without `--` those ending in .yaml, .yml or .ini, are the task files; so an option's value
# that is a task file name must be written --option=value. Earlier results in DIR (batch.csv, the
# shards' files and task list) are removed first; with --resume the shards skip tasks whose sub-folder
# holds a complete run of the same task (`scarasim batch --resume`) and the rest is as without it.
# The scarasim program: $SCARASIM, else `build/scarasim` of this repository, else `scarasim` on PATH.
set -euo pipefail
usage() { echo "usage: $0 --array A-B[:S] -o DIR [--resume] [sbatch options] [--] TASK..." >&2; exit 2; }
fail() { echo "slurm_submit: $*" >&2; exit 2; }

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
array="" dir="" resume="" sbatch_options=() tasks=()
while (($#)); do
  case "$1" in
    --array) (($# >= 2)) || usage; array="$2"; shift 2 ;;
    --array=*) array="${1#--array=}"; shift ;;
    -o|--output-dir) (($# >= 2)) || usage; dir="$2"; shift 2 ;;
    --resume) resume="--resume"; shift ;;
    --) shift; tasks+=("$@"); break ;;
    *.yaml|*.yml|*.ini) tasks+=("$1"); shift ;;
    *) sbatch_options+=("$1"); shift ;;
  esac
done
[ -n "$array" ] && [ -n "$dir" ] || usage
((${#tasks[@]})) || fail "no task files (.yaml, .yml or .ini; or after --)"
[[ "$array" =~ ^([0-9]+)-([0-9]+)(:([0-9]+))?$ ]] || fail "--array '$array' is not A-B or A-B:S (whole numbers)"
first=$((10#${BASH_REMATCH[1]})) last=$((10#${BASH_REMATCH[2]})) step=$((10#${BASH_REMATCH[4]:-1}))
((step >= 1)) || fail "--array '$array': the step must be at least 1"
((last >= first)) || fail "--array '$array': B must not be below A"
count=$(((last - first) / step + 1))

scarasim="${SCARASIM:-}"
if [ -z "$scarasim" ]; then
  if [ -x "$root/build/scarasim" ]; then scarasim="$root/build/scarasim"; else scarasim="$(command -v scarasim || true)"; fi
fi
[ -n "$scarasim" ] && [ -x "$scarasim" ] || fail "no scarasim program (build it, or set SCARASIM)"
scarasim="$(cd "$(dirname "$scarasim")" && pwd)/$(basename "$scarasim")"
command -v sbatch >/dev/null || fail "sbatch not found: is Slurm installed (scripts/slurm_local.sh start for a local test cluster)?"

mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
manifest="$dir/manifest.txt"
list=""
for t in "${tasks[@]}"; do
  [ -f "$t" ] || fail "'$t' is not a file"
  case "$t" in *$'\n'*) fail "a task file name with a line break cannot be listed" ;; esac
  abs="$(cd "$(dirname "$t")" && pwd)/$(basename "$t")"
  list+="$abs"$'\n'
done
printf '%s' "$list" >"$manifest.tmp.$$" && mv -f "$manifest.tmp.$$" "$manifest"
# A new batch: no results of an earlier one stay to be merged with it.
rm -f "$dir/batch.csv" "$dir/batch.tasks.csv" "$dir"/batch.*-of-*.csv

q() { printf '%q' "$1"; }
element="$dir/slurm_element.sh"
cat >"$element.tmp.$$" <<EOF
#!/usr/bin/env bash
# One element of the array job of scripts/slurm_submit.sh: shard i of N of the tasks in manifest.txt.
set -euo pipefail
id="\${SLURM_ARRAY_TASK_ID:?not run as an element of a Slurm array}"
min="\${SLURM_ARRAY_TASK_MIN:-$first}"
step="\${SLURM_ARRAY_TASK_STEP:-$step}"
count="\${SLURM_ARRAY_TASK_COUNT:-$count}"
i=\$(( (id - min) / step + 1 ))
mapfile -t tasks < $(q "$manifest")
exec $(q "$scarasim") batch $resume --shard "\$i/\$count" -j "\${SLURM_CPUS_PER_TASK:-1}" -o $(q "$dir") "\${tasks[@]}"
EOF
chmod +x "$element.tmp.$$" && mv -f "$element.tmp.$$" "$element"

jobid() { local out; out="$(cat)"; out="${out%%;*}"; [[ "$out" =~ ^[0-9]+$ ]] || fail "sbatch did not give a job id: $out"; echo "$out"; }
array_job="$(sbatch --parsable --job-name=scarasim-batch --array="$first-$last:$step" --chdir="$dir" \
  --output="$dir/slurm-%A_%a.out" "${sbatch_options[@]}" "$element" | jobid)"
merge_job="$(sbatch --parsable --job-name=scarasim-merge --dependency="afterany:$array_job" --chdir="$dir" \
  --output="$dir/slurm-merge-%j.out" "${sbatch_options[@]}" \
  --wrap="exec $(q "$scarasim") batch --merge $(q "$dir")" | jobid)"
echo "array job $array_job: $count elements (--array=$first-$last:$step), ${#tasks[@]} task files listed in $manifest"
echo "merge job $merge_job writes $dir/batch.csv when the array has ended"
echo "$merge_job"
