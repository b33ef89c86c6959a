#!/usr/bin/env bash
# The sanitizer run: builds the library, the simulator and the tests with AddressSanitizer and
# UndefinedBehaviorSanitizer (-DQUADSIM_SANITIZE=ON, RelWithDebInfo) in build-sanitize/ and runs
# the test suite under them, except the long flight sweeps and the install and script tests
# (the same code, flown many times over). Any sanitizer report fails its test. LeakSanitizer
# leaves out what the OpenGL stack (libOSMesa, llvmpipe) keeps allocated until the program
# exits: scripts/lsan.supp names those libraries; nothing of quadsim's is suppressed.
#
#   bash scripts/test-sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DQUADSIM_SANITIZE=ON >/dev/null
cmake --build build-sanitize -j"$jobs"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
cd build-sanitize
ctest --output-on-failure -j"$jobs" --timeout 1200 \
  -E 'TwentySeededForests|Tables|Install\.|Scripts\.|SweepSeedListsShardsResumeAndMerge'
