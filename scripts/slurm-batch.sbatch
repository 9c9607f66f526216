#!/usr/bin/env bash
# curvetrace batch as a Slurm job array: every array task renders its own shard
# of the inputs (curvetrace reads SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT,
# and SLURM_ARRAY_TASK_MIN / _STEP for arrays that do not start at 0), and all
# tasks write into one shared output folder, each with its own manifest.
#
#   sbatch --array=0-7 scripts/slurm-batch.sbatch scenes/*.json scenes/sheets/*.json
#
# The array size is the number of shards; any size works (shards may be empty).
# Environment (export before sbatch; Slurm passes the environment on):
#   CURVETRACE     the executable (default: curvetrace on PATH)
#   CT_OUT_DIR     output folder on a file system all nodes share (default: batch-out)
#   CT_BATCH_ARGS  more batch options, e.g. "--spp 64 --format png,exr"
# --resume is always on, so a requeued or re-submitted task skips what is done.
#SBATCH --job-name=curvetrace-batch
#SBATCH --array=0-3
#SBATCH --cpus-per-task=4
#SBATCH --output=curvetrace-batch-%A_%a.out
set -euo pipefail

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "slurm-batch.sbatch: submit with sbatch --array=0-(N-1), not as a plain script" >&2
  exit 2
fi
if [ "$#" -eq 0 ]; then
  echo "slurm-batch.sbatch: no scene or sheet files given" >&2
  exit 2
fi
exe="${CURVETRACE:-curvetrace}"
out="${CT_OUT_DIR:-batch-out}"
# Use exactly the CPUs Slurm allocated to this task (curvetrace also honours the
# affinity mask, this only makes the count explicit in the log).
threads="${SLURM_CPUS_PER_TASK:-0}"

echo "task ${SLURM_ARRAY_TASK_ID} of ${SLURM_ARRAY_TASK_COUNT:-?} on $(hostname), ${threads} threads"
# CT_BATCH_ARGS is split into words on purpose.
# shellcheck disable=SC2086
exec "$exe" batch "$@" --out-dir "$out" --threads "$threads" --resume ${CT_BATCH_ARGS:-}
