#!/usr/bin/env bash
# A Slurm job array that samples a large training set in parts: task i of the array runs
# mien-asm-train --shard (i+1)/N on the whole list and writes PARTS/part_<i+1>.yml; one merge
# (seconds, one core) then makes the model of one run from the N parts (docs/cli.md, "Batches on
# a cluster"). Submit the array, then the merge after it, with the same training options:
#   jid=$(sbatch --parsable --array=0-7 scripts/slurm_train.sbatch LIST PARTS --mirror)
#   sbatch --dependency=afterok:$jid --wrap "build/tools/mien-asm-train --merge PARTS/part_*.yml --mirror --out model.yml"
# LIST: a training list or folder (--data); PARTS: a shared folder for the parts. MIEN_TOOLS: the
# tools' folder (default: build/tools of this checkout). Run by hand with SLURM_ARRAY_TASK_ID and
# SLURM_ARRAY_TASK_COUNT set, it does one task's part.
#SBATCH --job-name=mien-train
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=mien-train-%A_%a.log
set -euo pipefail
data=${1:?usage: slurm_train.sbatch LIST PARTS [mien-asm-train options...]}
parts=${2:?usage: slurm_train.sbatch LIST PARTS [mien-asm-train options...]}
shift 2
root=${SLURM_SUBMIT_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
tools=${MIEN_TOOLS:-$root/build/tools}
task=${SLURM_ARRAY_TASK_ID:?not a Slurm array task: set SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT}
count=${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is unset}
mkdir -p "$parts"
exec "$tools/mien-asm-train" --data "$data" --shard "$((task + 1))/$count" \
  --threads "${SLURM_CPUS_PER_TASK:-0}" --out "$parts/part_$((task + 1)).yml" "$@"
