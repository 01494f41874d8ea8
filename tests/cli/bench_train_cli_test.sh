#!/usr/bin/env bash
# tests/cli/bench_train_cli_test.sh — `skyisle bench train --algo mappo` as
# README.md, docs/training.md and its --help show it, at tiny sizes: it runs to
# its report and prints both figures (env steps/s while training and of rollouts
# alone) and their ratio; a bad --algo is refused with a message naming the flag
# and a non-zero exit. Timings are not checked (the lead runs benchmarks).
# usage: bench_train_cli_test.sh SKYISLE_BIN SOURCE_DIR WORK_DIR
set -uo pipefail
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
check() {  # check NAME WANT_TEXT (in $out)
  if grep -q -- "$2" <<<"$out"; then echo "ok   $1"; else echo "FAIL $1: no '$2' in: $out"; fail=1; fi
}
out=$("$bin" bench train --algo mappo --agents 5 --envs 2 --max-steps 20 --ppo-epochs 1 --ppo-minibatches 1 \
        --threads 1 --repeat 1 2>&1); rc=$?
[ "$rc" -eq 0 ] || { echo "FAIL mappo: exited $rc: $out"; fail=1; }
check training "env steps/s while training (rollouts + PPO update): [1-9][0-9]*"
check alone "env steps/s of rollouts alone (same policy acting, no update): [1-9][0-9]*"
check ratio "training / rollouts alone: [0-9]"
check round "round: 2 envs x one episode of up to 20 steps; PPO 1 epochs x 1 minibatches"
grep -q "skyisle bench train --algo mappo" <<<"$("$bin" bench train --help)" ||
  { echo "FAIL: the --help example of --algo mappo is gone; update this test"; fail=1; }
# A bad --algo: refused before anything runs, naming the flag and its key.
out=$("$bin" bench train --algo mapo --repeat 1 2>&1); rc=$?
[ "$rc" -ne 0 ] || { echo "FAIL bad_algo: exited 0: $out"; fail=1; }
check bad_algo "bench train: --algo: config key 'algo': must be maddpg or mappo, got 'mapo'"
# MAPPO needs entity networks: --arch paper with --algo mappo is refused the same way.
out=$("$bin" bench train --algo mappo --arch paper --repeat 1 2>&1); rc=$?
[ "$rc" -ne 0 ] || { echo "FAIL mappo_paper: exited 0: $out"; fail=1; }
check mappo_paper "mappo needs entity networks"
exit $fail
