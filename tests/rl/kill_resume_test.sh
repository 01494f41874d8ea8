#!/usr/bin/env bash
# tests/rl/kill_resume_test.sh — SIGKILLs a real `skyisle train` mid-run, resumes
# it, and checks that it ends exactly where an uninterrupted run with the same
# seed ends: metrics.csv identical except the wall_s
# column, the same final checkpoint tensors, and no *.tmp file left behind.
# usage: kill_resume_test.sh SKYISLE_BIN SCENARIO WORKDIR
set -euo pipefail
bin=$1; scen=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
common=(--recipe paper-table2 --variant rainbow --episodes 24 --max-steps 400 --seed 7 --threads 2
        --set envs=2 --set buffer_size=30000 --set batch_size=64 --set warmup_steps=128
        --set train_every=2 --set checkpoint_every=2 --set bc_episodes=2 --set bc_epochs=2)

"$bin" train "$scen" "${common[@]}" --out "$work/full" > "$work/full.log" 2>&1

"$bin" train "$scen" "${common[@]}" --out "$work/killed" > "$work/killed.log" 2>&1 &
pid=$!
killed=0
for _ in $(seq 1 2400); do
  if [ -f "$work/killed/checkpoints/latest" ] && ! grep -q "ckpt_000002" "$work/killed/checkpoints/latest"; then
    kill -9 "$pid" 2>/dev/null && killed=1
    break
  fi
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.02
done
wait "$pid" 2>/dev/null || true
if [ "$killed" != 1 ]; then
  echo "FAIL: the run ended before it could be killed (make it longer)"; exit 1
fi
at=$(cat "$work/killed/checkpoints/latest")
if [ "$at" = "ckpt_000024.safetensors" ]; then
  echo "FAIL: killed only after the last checkpoint"; exit 1
fi
echo "killed with latest checkpoint $at"

"$bin" train "$scen" "${common[@]}" --out "$work/killed" --resume > "$work/resumed.log" 2>&1 || {
  echo "FAIL: resume failed:"; cat "$work/resumed.log"; exit 1; }

a=$(cut -d, -f1-12 "$work/full/metrics.csv")
b=$(cut -d, -f1-12 "$work/killed/metrics.csv")
if [ "$a" != "$b" ]; then
  echo "FAIL: metrics differ"; diff <(echo "$a") <(echo "$b") | head -20; exit 1
fi
if find "$work/killed" -name '*.tmp' | grep -q .; then
  echo "FAIL: temp files left:"; find "$work/killed" -name '*.tmp'; exit 1
fi
# The final checkpoints hold identical tensors (the metadata differs only in nothing
# timing-related, so the files are compared byte for byte).
if ! cmp -s "$work/full/checkpoints/ckpt_000024.safetensors" "$work/killed/checkpoints/ckpt_000024.safetensors"; then
  echo "FAIL: final checkpoints differ"; exit 1
fi
echo "PASS: resumed run identical to the uninterrupted run ($(wc -l < "$work/full/metrics.csv") lines)"
