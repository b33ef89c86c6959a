#!/usr/bin/env bash
# The demo: installs missing dependencies, builds (Release) and flies the autonomous mission
# through worlds/demo.yaml (pillars on the straight way to the goal: the camera sees them, the
# planner replans round each) with video. Writes out/demo/summary.json, out/demo/topview.png and
# out/demo/video.mp4.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
bash scripts/build.sh
mkdir -p out/demo
build/bin/quadsim fly --world worlds/demo.yaml --planner mjps --out out/demo --video out/demo/video.mp4 "$@"
