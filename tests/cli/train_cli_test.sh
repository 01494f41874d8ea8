#!/usr/bin/env bash
# tests/cli/train_cli_test.sh — `skyisle train` config handling end to end:
# recipes (--recipe NAME or PATH), warnings for keys without effect, and the
# generated docs/train-config-reference.md (docs/training.md "Recipes"), and the
# refusal of a run over the process's memory limit, a league run within its estimate.
# usage: train_cli_test.sh SKYISLE_BIN SOURCE_DIR WORKDIR CASE
# shellcheck source=tests/cli/cli_lib.sh
source "$(dirname "$0")/cli_lib.sh"
S5=$src/scenarios/5v5_rectangle.json
# Tiny runs: two short episodes, a small buffer.
small_buffer="--set buffer_size=1000 --set batch_size=32"
tiny="--episodes 2 --max-steps 20 $small_buffer"

case $case in
  recipe)
    # The recipe is the long command of assets/policies/README.md.
    run 0 "$bin" train "$S5" --recipe residual-capture-5v5 --seed 12 --out by_recipe $tiny
    ! grep -q "^warning:" err.txt || fail "a shipped recipe drew a warning: $(cat err.txt)"
    # (its --episodes 1500 --max-steps 1000 shrunk to the tiny run's)
    run 0 "$bin" train "$S5" --recipe paper-table2 --variant rainbow --blue rule --episodes 2 --max-steps 20 \
        --seed 12 --threads 1 --out by_set --set envs=2 --set gamma=0.999 --set nstep=5 --set train_every=10 \
        --set residual=rule-capture --set residual_logit=20 --set bc_episodes=0 --set warmup_steps=5000 \
        --set critic_warmup_updates=3000 --set explore_noise=0.1 --set actor_lr=1e-5 --set checkpoint_every=125 \
        --set keep_checkpoints=20 $small_buffer
    cmp -s by_recipe/config.json by_set/config.json || fail "recipe and --set line give different configs"
    grep -q '"episodes": 2,' by_recipe/config.json || fail "--episodes did not override the recipe"
    # A recipe file by path; --set wins over it.
    printf '{"description": "mine", "variant": "maddpg", "nstep": 4}\n' > mine.json
    run 0 "$bin" train "$S5" --recipe ./mine.json --set nstep=2 --out by_path $tiny
    grep -q '"variant": "maddpg",' by_path/config.json || fail "recipe file not applied"
    grep -q '"nstep": 2,' by_path/config.json || fail "--set did not win over the recipe"
    grep -q "warning: nstep=2 has no effect: n-step returns are off for variant maddpg" err.txt ||
      fail "no warning for nstep under maddpg: $(cat err.txt)"
    ;;
  recipe_errors)
    run 2 "$bin" train "$S5" --recipe no-such-recipe --out x
    grep -q "unknown recipe 'no-such-recipe' (shipped: entity-50v50, paper-table2, residual-capture, residual-capture-5v5" err.txt ||
      fail "$(cat err.txt)"
    printf '{"description": "bad", "gama": 0.9}\n' > bad.json
    run 2 "$bin" train "$S5" --recipe bad.json --out x
    grep -q "bad.json: unknown config key 'gama' (did you mean: gamma" err.txt || fail "$(cat err.txt)"
    printf '{"residual": "rule"}\n' > clash.json
    run 2 "$bin" train "$S5" --recipe clash.json --out x
    grep -q "clash.json: config key 'residual': flies the expert from the start: set bc_episodes=0" err.txt ||
      fail "$(cat err.txt)"
    [ ! -e x ] || fail "a refused run wrote its folder"
    ;;
  warning)
    run 0 "$bin" train "$S5" --set variant=maddpg --set nstep=5 --set per_alpha=0.7 --out w $tiny --recipe paper-table2
    grep -q "^warning: nstep=5 has no effect: n-step returns are off for variant maddpg$" err.txt || fail "$(cat err.txt)"
    grep -q "^warning: per_alpha=0.7 has no effect: prioritized replay is off for variant maddpg$" err.txt ||
      fail "$(cat err.txt)"
    run 0 "$bin" train "$S5" --recipe paper-table2 --set nstep=5 --out q $tiny --set bc_episodes=1 --set bc_epochs=1
    grep -q "^warning: with this gamma a capture is out of sight" err.txt || fail "no horizon warning: $(cat err.txt)"
    ! grep "^warning:" err.txt | grep -vq "capture is out of sight" || fail "warning for keys that apply: $(cat err.txt)"
    # A run's whole config.json names every key; only values off the defaults count.
    run 0 "$bin" train "$S5" --config q/config.json --out q2 $tiny
    ! grep "^warning:" err.txt | grep -vq "capture is out of sight" || fail "warnings for a whole config.json: $(cat err.txt)"
    printf '{"variant": "maddpg", "nstep": 3}\n' > part.json
    run 0 "$bin" train "$S5" --config part.json --out q3 $tiny
    grep -q "^warning: nstep=3 has no effect: n-step returns are off for variant maddpg$" err.txt ||
      fail "no warning for a key a partial --config names: $(cat err.txt)"
    ;;
  default_recipe)
    # Neither --recipe nor --config: the default recipe of the team size, named at the start (docs/training.md
    # "The default recipe"), with the horizon and the checkpoint sizes.
    # At 5 v 5 it is the from-scratch recipe (docs/training.md "From scratch").
    run 0 "$bin" train "$S5" --out d5 --episodes 2 --max-steps 20
    grep -q "^train: config scratch-mappo (the default); gamma 0.995 looks about 200 steps ahead, past the 200-step capture" \
      err.txt || fail "5v5 default not named: $(cat err.txt)"
    grep -q "^train: checkpoints: every 200 episodes.*MB on disk" err.txt || fail "no checkpoint line: $(cat err.txt)"
    ! grep -q "^warning:" err.txt || fail "the default drew a warning: $(cat err.txt)"
    grep -q '"algo": "mappo",' d5/config.json || fail "default recipe not applied"
    grep -q '"reward_overrides": "kill=5,failed_attack=0",' d5/config.json || fail "default recipe not applied"
    run 2 "$bin" train "$S5" --out bad5 --episodes 2 --max-steps 20 --set residual=rule
    grep -q "(the default recipe scratch-mappo sets algo=mappo on entity networks; --recipe paper-table2" err.txt ||
      fail "a refusal under the default does not name it: $(cat err.txt)"
    # At 7 v 7 it starts from the shipped 5 v 5 from-scratch policy, found from any directory.
    run 0 "$bin" train "$src/scenarios/7v7_rectangle.json" --out d7 --episodes 2 --max-steps 20
    grep -q "^train: config scratch-mappo-7v7 (the default); gamma 0.995 " err.txt || fail "7v7: $(cat err.txt)"
    grep -q "^train: init_from: red's networks start from .*assets/policies/5v5_rectangle_scratch.safetensors (episode 6200, 5 units; actors only" \
      err.txt || fail "7v7 default does not start from the 5v5 policy: $(cat err.txt)"
    grep -q '"init_from": "assets/policies/5v5_rectangle_scratch.safetensors",' d7/config.json || fail "7v7 init_from not recorded"
    run 0 "$bin" train "$src/scenarios/6v6_rectangle.json" --out d6 $tiny
    grep -q "^train: config residual-capture (the default)" err.txt || fail "6v6: $(cat err.txt)"
    # The paper's setup stays one recipe away, and says that its horizon cannot see a capture.
    run 0 "$bin" train "$S5" --recipe paper-table2 --out p $tiny
    grep -q "^train: config paper-table2; gamma 0.95 looks about 20 steps ahead, short of the 200-step capture" \
      err.txt || fail "paper-table2: $(cat err.txt)"
    grep -q "^warning: with this gamma a capture is out of sight" err.txt || fail "no horizon warning: $(cat err.txt)"
    ;;
  checkpoint_buffer)
    # auto: the replay buffer only in the latest checkpoint; always: in every one (two envs: episodes end in pairs).
    for mode in auto always; do
      run 0 "$bin" train "$S5" --recipe paper-table2 --out "$mode" --episodes 6 --max-steps 20 $small_buffer \
          --set checkpoint_every=2 --set bc_episodes=0 --set checkpoint_buffer=$mode
      for e in 2 4 6; do
        f=$mode/checkpoints/ckpt_00000$e.safetensors
        want=1; [ "$mode" = auto ] && [ "$e" != 6 ] && want=0
        head -c 4000 "$f" | grep -aq "\"replay_included\":\"$want\"" || fail "$f: replay_included is not $want"
      done
    done
    ;;
  memory_limit)
    # Under ulimit -v (RLIMIT_AS) or ulimit -d (RLIMIT_DATA) a run that would not fit is refused
    # before it allocates, naming its estimate, the limit and which limit it is (README "Memory").
    S50=$src/scenarios/50v50_rectangle.json
    under() { local opt=$1 kib=$2; shift 2; bash -c "ulimit $opt $kib && exec \"\$@\"" limited "$@"; }
    start=$SECONDS
    run 2 under -v 4194304 "$bin" train "$S50" --out as
    grep -Eq "^skyisle: this run needs about [0-9.]+ GB \(replay buffer .*\) but the limit is RLIMIT_AS \(ulimit -v\) at 4\.29 GB, which leaves [0-9.]+ GB for it; lower buffer_size" \
      err.txt || fail "refusal under ulimit -v: $(cat err.txt)"
    run 2 under -d 4194304 "$bin" train "$S50" --out data
    grep -q "but the limit is RLIMIT_DATA (ulimit -d) at 4.29 GB" err.txt || fail "refusal under ulimit -d: $(cat err.txt)"
    [ ! -e as ] && [ ! -e data ] || fail "a refused run wrote its folder"
    [ $((SECONDS - start)) -lt 30 ] || fail "the refusals took $((SECONDS - start)) s: they must come before allocating"
    # A run that fits trains under the same limit, and says which limit it was held against.
    run 0 under -v 4194304 "$bin" train "$S5" --out fits $tiny
    grep -q "^train: memory: about .* the limit is RLIMIT_AS (ulimit -v) at 4.29 GB" err.txt ||
      fail "no memory line naming the limit: $(cat err.txt)"
    ;;
  league_memory)
    # A league run's peak RSS stays within the estimate it prints: its opponents
    # fly actors-only copies of red (one per env), counted in the estimate.
    # (Full networks per env once took 2.9 GB at 20 v 20 against 1.37 GB estimated.)
    python3 - "$bin" "$src/scenarios/20v20_rectangle.json" <<'PY' || fail "league run over its memory estimate"
import re, resource, subprocess, sys
p = subprocess.run([sys.argv[1], "train", sys.argv[2], "--out", "league", "--episodes", "8", "--max-steps", "40",
                    "--set", "league=1", "--set", "envs=8", "--set", "bc_episodes=0", "--set", "residual=none",
                    "--set", "buffer_size=20000"], capture_output=True, text=True)
if p.returncode != 0:
    sys.exit(f"train exited {p.returncode}: {p.stderr}")
m = re.search(r"memory: about ([0-9.]+) GB", p.stderr)
if not m:
    sys.exit(f"no memory line: {p.stderr}")
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024 / 1e9
print(f"estimate {m.group(1)} GB, peak RSS {peak:.2f} GB")
sys.exit(0 if peak <= float(m.group(1)) else 1)
PY
    ;;
  config_reference)
    run 0 "$bin" train --config-reference
    cmp -s out.txt "$src/docs/train-config-reference.md" ||
      fail "docs/train-config-reference.md differs from train --config-reference"
    run 2 "$bin" train
    grep -q "no scenario file given" err.txt || fail "train without a scenario: $(cat err.txt)"
    run 0 "$bin" train --help
    for r in paper-table2 residual-capture-5v5 residual-capture-7v7 entity-50v50; do
      grep -q "^  $r  " out.txt || fail "train --help does not list recipe $r"
    done
    ;;
  *) fail "unknown case" ;;
esac
echo "ok ($case)"
