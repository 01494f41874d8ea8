#!/usr/bin/env bash
# tests/cli/bench_render_cli_test.sh — `skyisle bench render` as README.md and its
# --help show it, at a tiny size and iteration count: the built-in scenario, a
# shipped one and a replay. Timings are not checked (the lead runs benchmarks);
# that the command runs to its report is, so the documented example cannot rot.
# usage: bench_render_cli_test.sh SKYISLE_BIN SOURCE_DIR WORK_DIR
set -uo pipefail
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
fail=0
run() {  # run NAME WANT_TEXT ARGS...
  local name=$1 want=$2; shift 2
  local out rc
  out=$("$bin" bench render "$@" 2>&1); rc=$?
  if [ "$rc" -ne 0 ]; then echo "FAIL $name: skyisle bench render $* exited $rc: $out"; fail=1; return; fi
  if ! grep -q -- "$want" <<<"$out"; then echo "FAIL $name: no '$want' in: $out"; fail=1; return; fi
  echo "ok   $name"
}
# The --help example, `skyisle bench render --size 1280x720`, at 64x48 and 2 frames.
run builtin "frames/s: median" --size 64x48 --frames 2 --repeat 1
grep -q "Example: skyisle bench render --size" <<<"$("$bin" bench render --help)" ||
  { echo "FAIL: the --help example changed; update this test"; fail=1; }
run scenario "frames/s: median" --size 64x48 --frames 2 --repeat 1 --scenario "$src/scenarios/default.json"
run replay "png " --replay "$src/tests/data/replays/mid_battle_7v7.skyrep" --size 64x48 --every 50 --repeat 1 \
  --out "$work/frames"
exit $fail
