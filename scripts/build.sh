#!/usr/bin/env bash
# Configures and builds skyisle (Release, Ninja) into ./build. Used by the
# quick-start scripts and CI. Pass extra CMake options as arguments.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
ninja -C build -j"$jobs"
