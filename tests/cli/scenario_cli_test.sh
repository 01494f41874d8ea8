#!/usr/bin/env bash
# tests/cli/scenario_cli_test.sh — `skyisle validate` and `skyisle edit` end to end.
# usage: scenario_cli_test.sh SKYISLE_BIN SOURCE_DIR WORKDIR CASE
# shellcheck source=tests/cli/cli_lib.sh
source "$(dirname "$0")/cli_lib.sh"

case $case in
  validate_ranges)
    run 0 "$bin" validate "$src/scenarios/default.json"
    for f in huge_map huge_missiles huge_missile_delay spawn_in_solid_island polygon_with_center; do
      run 1 "$bin" validate "$src/tests/data/bad/$f.json"
      grep -q "$f.json: " out.txt || fail "$f: no FILE: PATH: MESSAGE line: $(cat out.txt)"
    done
    run 1 "$bin" validate "$src/tests/data/bad/misspelt_shape_with_vertices.json"
    [ "$(wc -l < out.txt)" = 1 ] || fail "polygn: expected one problem, got: $(cat out.txt)"
    grep -q 'shape: unknown value "polygn"' out.txt || fail "polygn: $(cat out.txt)"
    ;;
  validate_reference)
    run 0 "$bin" validate --reference
    cmp -s out.txt "$src/docs/scenario-reference.md" || fail "docs/scenario-reference.md differs from validate --reference"
    run 2 "$bin" validate
    grep -q "no scenario files" err.txt || fail "validate without files: $(cat err.txt)"
    ;;
  edit_usage)
    run 2 "$bin" edit "$src/scenarios/default.json"
    grep -q "nothing to do" err.txt || fail "edit without --script: $(cat err.txt)"
    # --save without --frames: the screenshot steps are reported as not written.
    printf '[{"screenshot": "a"}]' > shot.json
    run 0 "$bin" edit "$src/scenarios/default.json" --script shot.json --save saved.json --size 800x450
    grep -q "1 screenshot step(s) not written (no --frames)" out.txt || fail "$(cat out.txt)"
    [ -f saved.json ] || fail "saved.json not written"
    # A broken file opens (its problems in the Problems panel); saving it is refused.
    printf '[{"expect_problem": "islands[0].vertices"}]' > problems.json
    run 1 "$bin" edit "$src/tests/data/bad/self_intersecting_polygon.json" --script problems.json --save out.json \
        --size 800x450
    grep -q "not saved" err.txt || fail "bad file saved: $(cat err.txt)"
    [ ! -e out.json ] || fail "out.json written for a scenario with problems"
    run 1 "$bin" edit no_such_file.json --script problems.json
    # Every command that draws reads --size the same way: a usage error (exit 2)
    # naming the option, before any window, file or frame.
    for cmd in "edit $src/scenarios/default.json --script shot.json" "render $src/scenarios/default.json --out f" \
               "gui" "bench render" "bench ui"; do
      for size in 1280 12x9 axb 9000x10; do
        # shellcheck disable=SC2086
        run 2 "$bin" $cmd --size $size
        grep -q -- "--size: .*'$size'" err.txt || fail "$cmd --size $size: $(cat err.txt)"
      done
    done
    [ ! -e f ] || fail "render wrote frames for a bad --size"
    ;;
  edit_video)
    command -v ffmpeg > /dev/null || { echo "ffmpeg not installed: skipped"; exit 0; }
    printf '[{"wait": 10}, {"click_widget": "Rules"}, {"wait": 5}]' > s.json
    run 0 "$bin" edit "$src/scenarios/default.json" --script s.json --video session.mp4 --size 640x360
    [ -s session.mp4 ] || fail "no session.mp4"
    grep -qE "video session.mp4 \(([0-9]+) frames\)" out.txt || fail "$(cat out.txt)"
    frames=$(grep -oE "\(([0-9]+) frames\)" out.txt | grep -oE "[0-9]+")
    total=$(grep -oE "[0-9]+ frame\(s\)" out.txt | grep -oE "^[0-9]+")
    [ "$frames" = "$total" ] || fail "video has $frames frames, the session rendered $total"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok ($case)"
