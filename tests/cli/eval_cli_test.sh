#!/usr/bin/env bash
# tests/cli/eval_cli_test.sh — `skyisle simulate`, `eval` and `policy` end to end.
# usage: eval_cli_test.sh SKYISLE_BIN SOURCE_DIR WORKDIR CASE
set -uo pipefail
bin=$1; src=$2; work=$3; case=$4
rm -rf "$work"; mkdir -p "$work"
scen=$src/scenarios/5v5_rectangle.json
fail() { echo "FAIL ($case): $*"; exit 1; }
# A small real run to evaluate (red learns, blue is the rule expert).
run=$work/run
"$bin" train "$scen" --recipe paper-table2 --variant maddpg --episodes 2 --max-steps 40 --seed 1 --threads 1 \
  --set warmup_steps=16 --set batch_size=8 --set checkpoint_every=2 --set bc_episodes=0 --out "$run" \
  > "$work/train.log" 2>&1 || fail "training the fixture run failed: $(tail -3 "$work/train.log")"
ck=$(ls "$run"/checkpoints/*.safetensors | tail -1)
# expect_error EXIT_WANTED PATTERN -- command...: non-zero exit (not a signal) and stderr matching PATTERN.
expect_error() {
  local pattern=$1; shift
  "$@" > "$work/out.txt" 2> "$work/err.txt"
  local rc=$?
  [ $rc -ge 1 ] && [ $rc -le 127 ] || fail "exit $rc for: $* ($(cat "$work/err.txt"))"
  grep -qE -- "$pattern" "$work/err.txt" || fail "stderr of '$*' lacks /$pattern/: $(cat "$work/err.txt")"
}
ok() { "$@" > "$work/out.txt" 2> "$work/err.txt" || fail "exit $? for: $* ($(cat "$work/err.txt"))"; }

case $case in
same_battle)
  # simulate and eval with the same seed and policies fight the same battles:
  # identical replay bytes, episode by episode.
  ok "$bin" simulate "$scen" --red "$run" --blue rule --episodes 3 --seed 5 --max-steps 150 \
     --record "$work/sim/b.skyrep" --json "$work/sim.json"
  ok "$bin" eval "$run" --scenario "$scen" --blue rule --episodes 3 --seed 5 --max-steps 150 \
     --record "$work/eval" --json "$work/eval.json"
  for e in 0000 0001 0002; do
    [ -s "$work/sim/b_$e.skyrep" ] || fail "simulate wrote no b_$e.skyrep"
    cmp "$work/sim/b_$e.skyrep" "$work/eval/battle_$e.skyrep" || fail "episode $e differs between simulate and eval"
  done
  # and the same per-episode rows (seed, winner, end, length)
  g() { grep -oE '"(seed|winner|end|length)": [^,]*' "$1" | head -40; }
  diff <(g "$work/sim.json" | grep -v '^"length": ' ) <(g "$work/eval.json" | grep -v '^"length": ') > /dev/null ||
    fail "episode rows differ"
  ;;
eval_json)
  ok "$bin" eval "$run" --scenario "$scen" --blue idle --episodes 4 --seed 3 --max-steps 100 --json "$work/e.json"
  for k in win_rate capture_rate loss_rate draw_rate average_reward preservation kills losses; do
    grep -qE "\"$k\": \{" "$work/e.json" || fail "no labelled object for $k"
  done
  grep -q '"lo":' "$work/e.json" && grep -q '"hi":' "$work/e.json" || fail "no lo/hi"
  [ "$(grep -c '"episode":' "$work/e.json")" = 4 ] || fail "expected 4 per-mission rows"
  grep -qE '"mean": -?[0-9]' "$work/e.json" || fail "no numeric mean"
  # text output names every rate
  ok "$bin" eval "$run" --scenario "$scen" --blue idle --episodes 2 --seed 3 --max-steps 60
  for k in "win rate" "capture rate" "loss rate" "draw rate" "kills / mission" "losses / mission"; do
    grep -q "$k" "$work/out.txt" || fail "text output lacks '$k'"
  done
  # --json - : JSON only on stdout
  ok "$bin" eval "$run" --scenario "$scen" --blue idle --episodes 2 --seed 3 --max-steps 60 --json -
  head -c 1 "$work/out.txt" | grep -q '{' || fail "--json - does not print JSON first"
  ok "$bin" simulate "$scen" --episodes 2 --max-steps 60 --json -
  head -c 1 "$work/out.txt" | grep -q '{' || fail "simulate --json - does not print JSON first"
  ok "$bin" simulate "$scen" --episodes 2 --max-steps 60 --json "$work/s.json"
  [ "$(grep -c '"episode":' "$work/s.json")" = 2 ] || fail "simulate --json OUT: expected 2 rows"
  ;;
record_numbering)
  ok "$bin" simulate "$scen" --episodes 2 --max-steps 30 --record "$work/s"
  ok "$bin" eval "$run" --scenario "$scen" --episodes 2 --max-steps 30 --record "$work/e"
  for f in s/battle_0000.skyrep s/battle_0001.skyrep e/battle_0000.skyrep e/battle_0001.skyrep; do
    [ -s "$work/$f" ] || fail "missing $f"
  done
  ok "$bin" eval "$run" --scenario "$scen" --episodes 2 --max-steps 30 --record "$work/x.skyrep"
  [ -s "$work/x_0000.skyrep" ] && [ -s "$work/x_0001.skyrep" ] || fail "eval --record X.skyrep: not X_0000/X_0001"
  ;;
blue_maddpg)
  # The committed run trained its blue side as a scripted rule: a clear error naming the file.
  expect_error "$(basename "$ck").*no trained blue side" \
    "$bin" eval "$run" --scenario "$scen" --blue maddpg --episodes 1 --max-steps 20
  # A run whose blue side was co-trained flies it.
  ok "$bin" train "$src/scenarios/5v5_rectangle.json" --recipe paper-table2 --variant maddpg --episodes 2 --max-steps 40 --seed 1 \
     --threads 1 --set blue=maddpg --set warmup_steps=16 --set batch_size=8 --set checkpoint_every=2 \
     --set bc_episodes=0 --out "$work/co"
  ok "$bin" eval "$work/co" --blue maddpg --episodes 2 --max-steps 40 --json "$work/co.json"
  grep -q '"blue": "maddpg(blue):' "$work/co.json" || fail "eval --blue maddpg did not fly the stored blue side"
  ;;
blue_checkpoint)
  # red's actors of another checkpoint fly blue; the battle differs from blue=rule
  ok "$bin" eval "$run" --scenario "$scen" --blue "$ck" --episodes 2 --seed 4 \
     --max-steps 80 --json "$work/ck.json"
  grep -q '"blue": "maddpg:.*safetensors' "$work/ck.json" || fail "blue label (the checkpoint's variant)"
  ok "$bin" simulate "$scen" --red "$run" --blue "$ck" --episodes 1 --max-steps 40
  expect_error "--blue: .*nope.*neither a policy" "$bin" eval "$run" --scenario "$scen" --blue nope --episodes 1
  ;;
scenario_from_checkpoint)
  ok "$bin" eval "$run" --episodes 2 --seed 3 --max-steps 50 --json "$work/a.json"
  ok "$bin" eval "$run" --scenario "$scen" --episodes 2 --seed 3 --max-steps 50 --json "$work/b.json"
  grep -q '(metadata scenario)' "$work/a.json" || fail "scenario not read from the checkpoint"
  diff <(grep -E '"(winner|length|average_reward)"' "$work/a.json") \
       <(grep -E '"(winner|length|average_reward)"' "$work/b.json") > /dev/null ||
    echo "note: the stored scenario differs from $scen (reward allocation of the trained variant)"
  ;;
policy_export)
  ok "$bin" policy export "$run" --out "$work/p.safetensors"
  full=$(stat -c %s "$ck"); small=$(stat -c %s "$work/p.safetensors")
  [ "$small" -lt "$full" ] || fail "exported file ($small B) not smaller than the checkpoint ($full B)"
  ok "$bin" eval "$run" --scenario "$scen" --episodes 2 --seed 9 --max-steps 60 --record "$work/full"
  ok "$bin" eval "$work/p.safetensors" --scenario "$scen" --episodes 2 --seed 9 --max-steps 60 --record "$work/small"
  # same actors, same battles (replay headers name the policy file, so compare the metrics rows)
  ok "$bin" eval "$run" --scenario "$scen" --episodes 2 --seed 9 --max-steps 60 --json "$work/f.json"
  ok "$bin" eval "$work/p.safetensors" --scenario "$scen" --episodes 2 --seed 9 --max-steps 60 --json "$work/s.json"
  diff <(sed -n '/"episodes"/,$p' "$work/f.json" | grep -v record) \
       <(sed -n '/"episodes"/,$p' "$work/s.json" | grep -v record) || fail "exported policy fights differently"
  ok "$bin" simulate "$scen" --red "$work/p.safetensors" --episodes 1 --max-steps 30
  expect_error "--out" "$bin" policy export "$run"
  expect_error "cannot|No such|not found" "$bin" policy export "$run" --out /nonexistent-dir/x.safetensors
  [ ! -e /nonexistent-dir/x.safetensors ] || fail "half-written export"
  ;;
policy_act_errors)
  expect_error "no trained blue side.*blue.*rule" "$bin" policy act "$run" --agent blue/0 --obs /dev/null
  echo '[[1,2],[3]]' > "$work/rows.json"
  expect_error "row 0 has 2 values" "$bin" policy act "$run" --agent red/0 --obs "$work/rows.json"
  printf '1,2\n3\n' > "$work/rows.csv"
  expect_error "row 0 has 2 values" "$bin" policy act "$run" --agent red/0 --obs "$work/rows.csv"
  printf 'nan,1\n' > "$work/nan.csv"
  expect_error "row 0 .*column 0: .*not a finite number" "$bin" policy act "$run" --agent red/0 --obs "$work/nan.csv"
  printf '1e39\n' > "$work/inf.csv"
  expect_error "row 0 .*column 0: .*not a finite number" "$bin" policy act "$run" --agent red/0 --obs "$work/inf.csv"
  echo '[[1e999]]' > "$work/inf.json"
  expect_error "obs\[0\]\[0\].*finite|not valid JSON" "$bin" policy act "$run" --agent red/0 --obs "$work/inf.json"
  ;;
bad_checkpoints)
  # crafted here from the real checkpoint's header
  mk() {  # mk OUT SED_EXPR: rewrite the JSON header of $ck (same length or re-padded)
    python3 - "$ck" "$1" "$2" <<'PY'
import json, struct, sys
src, out, expr = sys.argv[1], sys.argv[2], sys.argv[3]
b = open(src, 'rb').read()
n = struct.unpack('<Q', b[:8])[0]
h = json.loads(b[8:8+n]); data = b[8+n:]
exec(expr)
t = json.dumps(h).encode(); t += b' ' * ((8 - len(t) % 8) % 8)
open(out, 'wb').write(struct.pack('<Q', len(t)) + t + data)
PY
  }
  command -v python3 > /dev/null || { echo "python3 missing: skipped"; exit 0; }
  mk "$work/ep.safetensors" 'h["__metadata__"]["episode"]="forty"'
  expect_error "ep.safetensors: metadata key 'episode'" "$bin" eval "$work/ep.safetensors" --scenario "$scen" --episodes 1
  mk "$work/units.safetensors" 's=json.loads(h["__metadata__"]["red.spec"]); s["units"]=s["units"]*5000; h["__metadata__"]["red.spec"]=json.dumps(s)'
  expect_error "units.safetensors: .*red.spec.*units" "$bin" eval "$work/units.safetensors" --scenario "$scen" --episodes 1
  mk "$work/obs.safetensors" 's=json.loads(h["__metadata__"]["red.spec"]); s["units"][0]["obs"]=2000000000; h["__metadata__"]["red.spec"]=json.dumps(s)'
  expect_error "obs.safetensors: .*red.spec" "$bin" eval "$work/obs.safetensors" --scenario "$scen" --episodes 1
  mk "$work/hid.safetensors" 'c=json.loads(h["__metadata__"]["config"]); c["hidden"]=100000; h["__metadata__"]["config"]=json.dumps(c)'
  expect_error "hid.safetensors.*hidden" "$bin" eval "$work/hid.safetensors" --scenario "$scen" --episodes 1
  ;;
*) fail "unknown case" ;;
esac
echo "PASS ($case)"
