#!/usr/bin/env bash
# The planner library as another project uses it: configured with -DQUADSIM_BUILD_SIM=OFF
# (Eigen, LBFGSpp and GoogleTest only), built with its tests, installed to a temporary prefix,
# and examples/plan_once.cpp built there by find_package(quadsim) in a project of its own
# (examples/installed/) and run; then, given a build directory of the whole project (the first
# argument), that build installed and examples/hover_once.cpp built against quadsim::sim and
# flown. Called by CTest (Install.FindPackageBuildsPlanOnce).
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
step() { echo "test-install: $*"; }
step "configure the planner alone (QUADSIM_BUILD_SIM=OFF) in $work/build"
cmake -S "$src" -B "$work/build" -DQUADSIM_BUILD_SIM=OFF -DCMAKE_BUILD_TYPE=Release > "$work/log" 2>&1 ||
  { cat "$work/log"; exit 1; }
step "build it (libraries, tests, examples)"
cmake --build "$work/build" -j2 > "$work/log" 2>&1 || { tail -50 "$work/log"; exit 1; }
step "install to $work/prefix"
cmake --install "$work/build" --prefix "$work/prefix" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
step "build examples/plan_once.cpp against the installed package"
cmake -S "$src/examples/installed" -B "$work/user" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
cmake --build "$work/user" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
step "run it"
"$work/user/plan_once"

# the testbed too, when this build has it: the build tree that called this script installed as
# it is, and examples/hover_once.cpp built against it and flown with the installed model
build="${1:-}"
if [ -n "$build" ] && [ -f "$build/CMakeCache.txt" ] &&
  grep -q '^QUADSIM_BUILD_SIM:BOOL=ON' "$build/CMakeCache.txt"; then
  step "install the whole build ($build) to $work/prefix_sim"
  cmake --install "$build" --prefix "$work/prefix_sim" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
  step "build examples/plan_once.cpp and examples/hover_once.cpp against it (quadsim::sim)"
  cmake -S "$src/examples/installed" -B "$work/user_sim" -DCMAKE_PREFIX_PATH="$work/prefix_sim" \
    -DCMAKE_BUILD_TYPE=Release > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
  cmake --build "$work/user_sim" -j2 > "$work/log" 2>&1 || { tail -50 "$work/log"; exit 1; }
  [ -x "$work/user_sim/hover_once" ] || { echo "test-install: hover_once was not built"; exit 1; }
  step "fly it with the installed model ($work/prefix_sim/share/quadsim)"
  QUADSIM_DATA_DIR="$work/prefix_sim/share/quadsim" "$work/user_sim/hover_once"
  "$work/prefix_sim/bin/quadsim" config > /dev/null
fi
