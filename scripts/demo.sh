#!/usr/bin/env bash
# The demo: installs missing dependencies, builds (Release) and flies the default mission of the
# default world with video. Writes out/demo/summary.json and out/demo/video.mp4.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
bash scripts/build.sh
mkdir -p out/demo
build/bin/quadsim fly --world worlds/default.yaml --planner mjps --out out/demo --video out/demo/video.mp4 "$@"
