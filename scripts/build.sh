#!/usr/bin/env bash
# Configures and builds skyisle (Release, Ninja) into ./build. Used by the
# quick-start scripts and CI.
#   scripts/build.sh [--target T]... [CMAKE_OPTIONS...]
# Without --target every target is built (tests and benchmarks included).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
targets=()
cmake_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --target) targets+=("$2"); shift 2 ;;
    *) cmake_args+=("$1"); shift ;;
  esac
done
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" >/dev/null
ninja -C build -j"$jobs" "${targets[@]}"
