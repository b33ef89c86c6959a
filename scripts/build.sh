#!/usr/bin/env bash
# Configures and builds quadsim (Release) in build/. Idempotent; extra arguments go to CMake.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$jobs"
