#!/usr/bin/env bash
# tests/cli/readme_figures_test.sh — the eval figures quoted in
# assets/policies/README.md reproduce: for each policy and seed row of its table
# (999, 4242, 7: wins %, captures, the rule expert's own wins) it runs the quoted
# commands at that seed (`eval FILE --scenario SCEN --blue rule --episodes 100`,
# `simulate SCEN --red rule --blue rule --episodes 100 --max-steps 1000`), so the
# README cannot drift from the binary. A few seconds in all.
# usage: readme_figures_test.sh SKYISLE_BIN SOURCE_DIR
set -uo pipefail
bin=$1; src=$2
readme=$src/assets/policies/README.md
cd "$src" || { echo "FAIL: no $src"; exit 1; }
failures=0; checked=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
file=""
# Rows: | `5v5_rectangle.safetensors` | 999 | 56 % [46.2, 65.3] | 39 | 42 % |  or  | | 4242 | ... |
while IFS='|' read -r _ name seed wins caps expert _; do
  name=$(tr -d ' `' <<<"$name"); seed=$(tr -d ' ' <<<"$seed")
  [ -n "$name" ] && file=$name
  [[ $seed =~ ^[0-9]+$ ]] || continue
  wins=$(sed -E 's/ *([0-9]+) %.*/\1/' <<<"$wins"); caps=$(tr -d ' ' <<<"$caps")
  expert=$(sed -E 's/ *([0-9]+) %.*/\1/' <<<"$expert")
  scen=scenarios/$(grep -oE '^[0-9]+v[0-9]+_rectangle' <<<"$file").json  # 5v5_rectangle_scratch: 5v5_rectangle
  out=$("$bin" eval "assets/policies/$file" --scenario "$scen" --blue rule --episodes 100 --seed "$seed") ||
    { fail "eval $file --seed $seed exited"; continue; }
  got_wins=$(sed -nE 's/.*win rate .*\(([0-9]+) of 100\)/\1/p' <<<"$out")
  got_caps=$(sed -nE 's/.*capture rate .*\(([0-9]+) of 100\)/\1/p' <<<"$out")
  got_expert=$("$bin" simulate "$scen" --red rule --blue rule --episodes 100 --seed "$seed" --max-steps 1000 |
               tail -1 | sed -nE 's/.*red \(rule\) wins ([0-9]+),.*/\1/p')
  [ "$got_wins" = "$wins" ] || fail "$file seed $seed: README quotes $wins wins, eval gives $got_wins"
  [ "$got_caps" = "$caps" ] || fail "$file seed $seed: README quotes $caps captures, eval gives $got_caps"
  [ "$got_expert" = "$expert" ] || fail "$file seed $seed: README quotes the expert at $expert, simulate gives $got_expert"
  checked=$((checked + 1))
done < <(grep -E '^\| (`[0-9]+v[0-9]+_rectangle[a-z_]*\.safetensors`)? *\| [0-9]+ \|' "$readme")
[ "$checked" -ge 18 ] || fail "only $checked rows of $readme read (expected the rows at 999, 4242, 7 of each file)"
[ "$failures" -eq 0 ] || exit 1
echo "ok: $checked quoted rows of $readme reproduce"
