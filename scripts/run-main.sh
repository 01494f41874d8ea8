#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job:
# the shipped trained red (assets/policies/5v5_rectangle.safetensors, residual
# actors on the rule expert's capture doctrine) against the rule expert on the
# 5 v 5 scenario it was trained for, at a seed where it captures the island
# (283 steps). The battle is recorded to out/main.skyrep, its outcome printed,
# rendered to PNG frames (and an .mp4 when ffmpeg is present), and the command
# that measures the policy over 100 missions is printed last (README "Quick start").
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh --target skyisle   # only what the main job runs
mkdir -p out
scenario=scenarios/5v5_rectangle.json
policy=assets/policies/5v5_rectangle.safetensors
./build/skyisle simulate "$scenario" --red "$policy" --blue rule --episodes 1 --seed 999 --max-steps 1000 \
  --record out/main.skyrep
./build/skyisle replay info out/main.skyrep
if ./build/skyisle render --help >/dev/null 2>&1; then
  video_args=()
  command -v ffmpeg >/dev/null 2>&1 && video_args=(--video out/main.mp4)
  ./build/skyisle render out/main.skyrep --out out/frames --every 2 --fps 15 "${video_args[@]}"
fi
echo "measure it over 100 missions (assets/policies/README.md): ./build/skyisle eval $policy --blue rule --episodes 100 --seed 999"
