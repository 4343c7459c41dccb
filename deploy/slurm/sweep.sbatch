#!/usr/bin/env bash
# A fathom sweep as a Slurm job array: one array task per shard of the sweep.
#
#   sbatch --array=0-15 deploy/slurm/sweep.sbatch SCENE OUT [fathom sweep options...]
#   # once every task is done (or submit with --wait, or as a job with --dependency=afterok):
#   fathom merge -o OUT OUT/results.shard-*-of-16.csv
#
# SCENE and OUT must be on storage every node sees. The array's size is the shard count
# (N = SLURM_ARRAY_TASK_COUNT); task I runs shard I/N with as many threads as its
# --cpus-per-task. FATHOM names the binary (default: `fathom` on PATH). The options after OUT
# are passed to `fathom sweep` as they are (--seeds, --uncertainty, --controllers,
# --duration, --first-seed); every task must be given the same ones.
#SBATCH --job-name=fathom-sweep
#SBATCH --output=fathom-sweep-%A_%a.out
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 SCENE OUT [fathom sweep options...]" >&2
  exit 2
fi
scene="$1"
out="$2"
shift 2
: "${SLURM_ARRAY_TASK_ID:?submit this script as a job array: sbatch --array=0-(N-1)}"
count="${SLURM_ARRAY_TASK_COUNT:?}"
index=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
# --resume: a task that was preempted and requeued continues from the rows its shard's
# partial file holds (a first start has none and runs the shard from its beginning).
exec "${FATHOM:-fathom}" sweep "$scene" --shard "$index/$count" -o "$out" --quiet --resume \
  --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
