#!/usr/bin/env bash
# A Slurm job array that makes the portraits of a large batch: task i of the array runs
# mien-portrait --shard (i+1)/N on the whole input list, so that N tasks together make exactly
# one run's outputs (docs/cli.md, "Batches on a cluster"). Submit it with as many tasks as parts:
#   sbatch --array=0-99 scripts/slurm_portraits.sbatch LIST OUT [mien-portrait options...]
# LIST: one image path per line; OUT: the shared output folder (every task writes its own inputs'
# folders there). MIEN_TOOLS: the tools' folder (default: build/tools of this checkout).
# Run by hand with SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT set, it does one task's part.
#SBATCH --job-name=mien-portraits
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=mien-portraits-%A_%a.log
set -euo pipefail
list=${1:?usage: slurm_portraits.sbatch LIST OUT [mien-portrait options...]}
out=${2:?usage: slurm_portraits.sbatch LIST OUT [mien-portrait options...]}
shift 2
root=${SLURM_SUBMIT_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
tools=${MIEN_TOOLS:-$root/build/tools}
task=${SLURM_ARRAY_TASK_ID:?not a Slurm array task: set SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT}
count=${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is unset}
mapfile -t inputs <"$list"
exec "$tools/mien-portrait" --shard "$((task + 1))/$count" --threads "${SLURM_CPUS_PER_TASK:-0}" \
  --out "$out" "$@" -- "${inputs[@]}"
