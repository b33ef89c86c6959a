#!/usr/bin/env bash
# Flies the sweeps behind the published flight figures again, each into its own folder with its
# sweep.json:
#
#   bash scripts/measure.sh GROUP... [--out DIR] [--jobs N] [--seeds A-B]
#
# Groups (the tables they fill):
#   pace        docs/pace.md: mjps on seeds 1-100, 5001-5100 and 11001-11100 at 2 m/s, 3 m/s^2
#               and at 3 m/s, 4 m/s^2 (six sweeps)
#   faults      docs/faults.md: mjps on seeds 1-100 with each profile of configs/faults/
#   tables      docs/comparison.md: quadsim tables on seeds 1-100 (Tables I and II), and all four
#               planners on seeds 5001-5100
#   all         the three
# Each sweep prints its result line as it finishes. With --seeds, every sweep flies that range
# instead of its own (a quick check that everything runs: --seeds 1-2). Folders already holding
# runs are resumed, not flown again (a tables folder with its tables.json is kept). On 2 cores:
# pace about 25 minutes, faults 35, tables 65.
# Exit status: 2 for bad arguments, else that of the first command that failed.
set -euo pipefail
usage() {
  echo "usage: $0 pace|faults|tables|all... [--out DIR] [--jobs N] [--seeds A-B]" >&2
  exit 2
}
here="$(cd "$(dirname "$0")/.." && pwd)"
quadsim="${QUADSIM:-$here/build/bin/quadsim}"
out=out/measure
jobs=2
seeds=""
groups=()
while [ $# -gt 0 ]; do
  case "$1" in
    pace | faults | tables) groups+=("$1") ;;
    all) groups+=(pace faults tables) ;;
    --out) [ $# -ge 2 ] || usage; out="$2"; shift ;;
    --jobs) [ $# -ge 2 ] || usage; jobs="$2"; shift ;;
    --seeds) [ $# -ge 2 ] || usage; seeds="$2"; shift ;;
    *) echo "$0: unknown argument '$1'" >&2; usage ;;
  esac
  shift
done
[ ${#groups[@]} -gt 0 ] || usage
case "$jobs" in
  '' | *[!0-9]* | 0)
    echo "$0: --jobs must be a positive whole number (got '$jobs')" >&2
    exit 2
    ;;
esac
if [ ! -x "$quadsim" ]; then
  echo "$0: $quadsim not found: build first (bash scripts/build.sh)" >&2
  exit 2
fi
fast="--set reference.waypoint_max_speed_mps=3 --set reference.waypoint_max_accel_mps2=4"

# sweep DIR SEEDS [options...]: one sweep, resumed when DIR holds runs already
sweep() {
  local dir="$out/$1" range="${seeds:-$2}"
  shift 2
  local resume=()
  if [ -e "$dir/runs.jsonl" ]; then resume=(--resume); fi
  echo "== $dir (seeds $range)"
  "$quadsim" sweep --seeds "$range" --jobs "$jobs" --out "$dir" "${resume[@]}" "$@"
}

for group in "${groups[@]}"; do
  case "$group" in
    pace)
      for block in 1-100 5001-5100 11001-11100; do
        sweep "pace/2mps_$block" "$block"
        # shellcheck disable=SC2086
        sweep "pace/3mps_$block" "$block" $fast
      done
      ;;
    faults)
      sweep faults/none 1-100
      for profile in "$here"/configs/faults/*.yaml; do
        name="$(basename "$profile" .yaml)"
        sweep "faults/$name" 1-100 --config "$profile"
      done
      ;;
    tables)
      echo "== $out/tables (seeds ${seeds:-1-100})"
      if [ -e "$out/tables/tables.json" ]; then
        echo "$out/tables/tables.json exists: kept (remove the folder to fly it again)"
      else
        # a run cut short cannot be resumed: its folder is replaced
        force=()
        if [ -e "$out/tables" ]; then force=(--force); fi
        "$quadsim" tables --seeds "${seeds:-1-100}" --jobs "$jobs" --out "$out/tables" "${force[@]}"
      fi
      sweep comparison_5001-5100 5001-5100 --planner mjps,ego,eni,ei
      ;;
  esac
done
