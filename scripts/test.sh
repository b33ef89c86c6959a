#!/usr/bin/env bash
# The test command: installs missing dependencies, builds and runs the whole test suite through
# CTest. `.ci/run` calls exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j2 --timeout 600
