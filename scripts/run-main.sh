#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job on
# the default scenario — a rule-vs-rule battle, recorded to out/default.skyrep,
# its outcome and metrics printed, then rendered to PNG frames (and an .mp4 when
# ffmpeg is present).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh --target skyisle   # only what the main job runs
mkdir -p out
./build/skyisle simulate scenarios/default.json --red rule --blue rule --seed 1 \
  --record out/default.skyrep
./build/skyisle replay info out/default.skyrep
if ./build/skyisle render --help >/dev/null 2>&1; then
  video_args=()
  command -v ffmpeg >/dev/null 2>&1 && video_args=(--video out/default.mp4)
  ./build/skyisle render out/default.skyrep --out out/frames --every 1 --fps 15 "${video_args[@]}"
fi
