#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, and run every test
# (GoogleTest suites, CLI and sanitizer checks, snapshot comparisons) via ctest.
# Headless: rendering goes through OSMesa, the window test through Xvfb.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 900
