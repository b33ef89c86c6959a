#!/usr/bin/env bash
# A sweep as a Slurm job array: one array task per shard, each on its own node or core.
#
#   sbatch --array=1-N scripts/sweep-slurm.sh OUT N [sweep options...]
#   sbatch --array=1-8 scripts/sweep-slurm.sh /shared/sweep_1000 8 --seeds 1-1000 --planner mjps,ego
#
# Task K flies shard K/N into OUT/shard_K (resuming it when it holds runs: a requeued task goes
# on where it stopped). OUT must be on a file system every node sees, and every node needs the
# same build (the runs record its commit). When all tasks are done:
#
#   build/bin/quadsim sweep merge OUT/shard_* --out OUT
#
#SBATCH --job-name=quadsim-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=quadsim-sweep-%A_%a.log
set -euo pipefail
if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=1-N $0 OUT N [quadsim sweep options...]" >&2
  exit 2
fi
out="$1"
n="$2"
shift 2
k="$SLURM_ARRAY_TASK_ID"
here="${SLURM_SUBMIT_DIR:-$(cd "$(dirname "$0")/.." && pwd)}"
quadsim="${QUADSIM:-$here/build/bin/quadsim}"
resume=()
[ -e "$out/shard_$k/runs.jsonl" ] && resume=(--resume)
exec "$quadsim" sweep --quiet --shard "$k/$n" --out "$out/shard_$k" "${resume[@]}" "$@"
