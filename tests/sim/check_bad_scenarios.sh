#!/usr/bin/env bash
# tests/sim/check_bad_scenarios.sh CHECKER BAD_DIR [GOOD_DIR...]
# Runs the ASan/UBSan scenario checker over every broken scenario: each must fail
# cleanly (exit 1, a "FILE: ..." message, no sanitizer report), and every file in
# the GOOD_DIRs must pass (exit 0). Bad input is reported, never a crash.
set -u
checker=$1; bad_dir=$2; shift 2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fail=0; n_bad=0; n_good=0
for f in "$bad_dir"/*; do
  [ -f "$f" ] || continue
  n_bad=$((n_bad + 1))
  out=$("$checker" "$f" 2>&1); rc=$?
  if [ "$rc" -ne 1 ]; then echo "FAIL $f: exit $rc (want 1)"; fail=1; fi
  if ! grep -q "^$f: " <<<"$out"; then echo "FAIL $f: no 'FILE: PATH: MESSAGE' line"; fail=1; fi
  if grep -qE "AddressSanitizer|LeakSanitizer|runtime error:" <<<"$out"; then
    echo "FAIL $f: sanitizer report"; echo "$out"; fail=1
  fi
done
for d in "$@"; do
  for f in "$d"/*.json; do
    [ -f "$f" ] || continue
    n_good=$((n_good + 1))
    out=$("$checker" "$f" 2>&1); rc=$?
    if [ "$rc" -ne 0 ]; then echo "FAIL $f: exit $rc (want 0)"; echo "$out"; fail=1; fi
  done
done
# A missing file is an error too, not a crash.
out=$("$checker" "$bad_dir/does-not-exist.json" 2>&1); rc=$?
if [ "$rc" -ne 1 ] || ! grep -q "cannot read file" <<<"$out"; then echo "FAIL missing file: exit $rc: $out"; fail=1; fi
if [ "$n_bad" -lt 12 ]; then echo "FAIL only $n_bad bad files (want >= 12)"; fail=1; fi
echo "checked $n_bad bad and $n_good good scenario files"
exit $fail
