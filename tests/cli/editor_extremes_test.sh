#!/usr/bin/env bash
# tests/cli/editor_extremes_test.sh — `skyisle edit` opens a scenario that fails
# validation so the user can mend it (tests/ui/README.md "Scenarios that fail validation"); so every file
# the JSON reader takes must open, draw, take clicks and drags, and close without
# a crash, whatever its numbers (a map 1e39 or 1e-300 wide, islands at 1e300,
# spawn radii of 1e30), at every window size `--size` accepts (16..8192 a side).
#   every tests/data/bad and shipped scenario, 1600x900, clicks/drags/edits/undo
#     (tests/ui/extreme_interactions.json): exit 0
#   the out-of-range ones at the extreme sizes 16x16, 16x8192, 8192x16, 640x360
#     and one at 8192x8192, opened and drawn: exit 0
#   a map 1e39 wide lists map.width in the Problems panel (extreme_map_problem.json)
# usage: editor_extremes_test.sh SKYISLE_BIN SOURCE_DIR
set -uo pipefail
bin=$1; src=$2
fail=0 runs=0
waits=$(mktemp --suffix=.json)
trap 'rm -f "$waits"' EXIT
echo '[{"wait": 3}]' >"$waits"
edit() {  # edit FILE SIZE SCRIPT
  local out rc
  out=$("$bin" edit "$1" --size "$2" --script "$3" 2>&1); rc=$?
  runs=$((runs + 1))
  # Exit 1 is allowed only for a file that does not open at all (malformed JSON,
  # a directory): the editor then keeps its scenario and says why; never a crash.
  if [ "$rc" -ne 0 ]; then
    echo "FAIL skyisle edit $1 --size $2 --script $(basename "$3"): exit $rc"
    tail -3 <<<"$out"
    fail=1
  fi
}
for f in "$src"/tests/data/bad/*.json "$src"/tests/data/good/*.json "$src"/scenarios/*.json; do
  edit "$f" 1600x900 "$src/tests/ui/extreme_interactions.json"
done
extremes="huge_map map_width_1e12 map_width_tiny map_negative zero_size_map island_far_away polygon_huge_vertices
          spawn_radius_huge everything_extreme many_problems"
for name in $extremes; do
  for size in 16x16 16x8192 8192x16 640x360; do edit "$src/tests/data/bad/$name.json" "$size" "$waits"; done
done
edit "$src/tests/data/bad/everything_extreme.json" 8192x8192 "$waits"
edit "$src/tests/data/bad/huge_map.json" 1600x900 "$src/tests/ui/extreme_map_problem.json"
echo "editor extremes: $runs sessions, $([ $fail = 0 ] && echo all closed cleanly || echo FAILURES)"
exit $fail
