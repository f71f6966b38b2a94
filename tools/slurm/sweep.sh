#!/bin/bash
# A halfdr sweep as a Slurm array job: one array task per shard, each writing its own
# results file; `halfdr report` reads them all once every task has finished.
#
#   sbatch --array=0-7 tools/slurm/sweep.sh GRID.yaml 8 [OUT_DIR]
#
# Task K runs shard K/N of the grid (N, the number of shards, is the second argument) into
# OUT_DIR/results-K.jsonl; OUT_DIR defaults to the directory sbatch was called from.
# HALFDR names the halfdr binary (default: the one on PATH). A task that was stopped (time
# limit, preemption) picks up where it stopped when it runs again with the same arguments,
# e.g. `sbatch --array=3 tools/slurm/sweep.sh GRID.yaml 8`: N stays the grid's shard count,
# whatever the size of the array that runs them.
#SBATCH --job-name=halfdr-sweep
#SBATCH --output=sweep-%a.log
set -euo pipefail
if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=0-(N-1) $0 GRID.yaml N [OUT_DIR]" >&2
  exit 2
fi
grid=$1
shards=$2
out=${3:-${SLURM_SUBMIT_DIR:-.}}
"${HALFDR:-halfdr}" sweep --grid "$grid" --shard "$SLURM_ARRAY_TASK_ID/$shards" \
  --out "$out/results-$SLURM_ARRAY_TASK_ID.jsonl"
