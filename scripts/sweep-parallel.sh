#!/usr/bin/env bash
# A sweep in N shards run side by side by GNU parallel (Debian package `parallel`), then merged:
#
#   bash scripts/sweep-parallel.sh OUT N [sweep options...]
#   bash scripts/sweep-parallel.sh out/sweep_100 4 --seeds 1-100 --planner mjps,ego
#
# Shard K of N flies every N-th seed of the list from the K-th (quadsim sweep --shard K/N) into
# OUT/shard_K; `quadsim sweep merge` then writes OUT/runs.jsonl and OUT/sweep.json from all of
# them. On several machines, run the shards there (the same commit and options; see
# scripts/sweep-slurm.sh) and merge their folders. Re-running resumes each shard.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 OUT N [quadsim sweep options...]" >&2
  exit 2
fi
out="$1"
n="$2"
shift 2
case "$n" in '' | *[!0-9]* | 0) echo "$0: N must be a positive whole number (got '$n')" >&2; exit 2 ;; esac
command -v parallel > /dev/null || { echo "$0: GNU parallel not found (apt-get install parallel)" >&2; exit 2; }
here="$(cd "$(dirname "$0")/.." && pwd)"
quadsim="${QUADSIM:-$here/build/bin/quadsim}"
mkdir -p "$out"
# each shard resumes its own folder when it holds runs already
parallel --will-cite --halt now,fail=1 --jobs "$n" \
  "$quadsim" sweep --quiet --shard {}/"$n" --out "$out"/shard_{} \
  '$(test -e' "$out"/shard_{}/runs.jsonl '&& echo --resume)' "$@" ::: $(seq 1 "$n")
shards=()
for k in $(seq 1 "$n"); do shards+=("$out/shard_$k"); done
"$quadsim" sweep merge "${shards[@]}" --force --out "$out"
