#!/usr/bin/env bash
# scripts/mutants.sh — mutation checks (README "Mutation checks"): applies each
# one-line mutation of tests/mutants/mutants.txt to a scratch copy of the
# repository, builds the named targets there and runs only the tests that should
# kill it (ctest -R REGEX). A mutant is
#   killed     a test failed (or the mutated code no longer builds: "stillborn"),
#   survived   every selected test passed: a missing test, or an equivalent mutant
#              (the reason goes in the list's comment next to it).
# The copy is the working tree's tracked files (uncommitted edits included) in
# build/mutants/src, built in build/mutants/src/build with the shared ccache:
# its sources sit at the same relative place as ./build's, so only the mutated
# file compiles anew.
#   scripts/mutants.sh [-k] [ID_REGEX]     (-k: keep going past a stale pattern)
# Prints one line per mutant and "mutants: K killed, S survived (rate)"; exits 1
# when a mutant survives that the list does not mark "survives:".
set -uo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
list=${MUTANTS_LIST:-tests/mutants/mutants.txt}
keep_going=0
if [ "${1:-}" = "-k" ]; then keep_going=1; shift; fi
only=${1:-.}
scratch=$repo/build/mutants/src
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-/work} CCACHE_DIR=${CCACHE_DIR:-/work/.ccache}
jobs=${MUTANT_JOBS:-2}

# Fresh copy of the tracked files; tar keeps their mtimes, so ninja rebuilds only what changed.
mkdir -p "$scratch"
git ls-files -z | tar --null -T - -cf - | tar -xf - -C "$scratch"
# ccache when the machine has it (scripts/install-deps.sh does not install it).
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
if [ ! -f "$scratch/build/build.ninja" ]; then
  cmake -S "$scratch" -B "$scratch/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKYISLE_PYTHON=ON \
    -DSKYISLE_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null ||
    { echo "mutants: cmake failed in $scratch/build" >&2; exit 2; }
fi
# The unmutated copy must build: otherwise every mutant would count as stillborn (killed).
ninja -C "$scratch/build" -j"$jobs" >"$scratch/build/baseline.log" 2>&1 ||
  { echo "mutants: the unmutated copy does not build (see $scratch/build/baseline.log)" >&2; exit 2; }

killed=0 survived=0 stillborn=0 unexpected=0 stale=0
log=$scratch/build/mutants.log
: >"$log"
# Each line: ID | FILE | FIND | REPLACE | CTEST_REGEX | TARGETS [| survives: why]
# FIND is a literal text that must occur exactly once in FILE.
while IFS= read -r line; do
  case "$line" in ''|'#'*) continue ;; esac
  IFS=$'\x1f' read -r id file find repl regex targets note < <(
    python3 -c 'import sys; f=[x.strip() for x in sys.argv[1].split(" | ")]; f+=[""]*(7-len(f)); print("\x1f".join(f[:6]+[" | ".join(f[6:]).strip()]))' "$line")
  [[ "$id" =~ $only ]] || continue
  src=$scratch/$file
  orig=$(mktemp)
  cp -p "$src" "$orig"
  if ! python3 - "$src" "$find" "$repl" <<'PY'
import sys
path, find, repl = sys.argv[1:4]
text = open(path).read()
n = text.count(find)
if n != 1:
    sys.stderr.write(f"{path}: pattern occurs {n} times: {find}\n")
    sys.exit(1)
open(path, "w").write(text.replace(find, repl))
PY
  then
    echo "STALE     $id: pattern not found exactly once in $file"
    stale=$((stale + 1))
    rm -f "$orig"
    [ "$keep_going" = 1 ] && continue
    exit 2
  fi
  verdict=""
  # shellcheck disable=SC2086
  if ! ninja -C "$scratch/build" -j"$jobs" $targets >>"$log" 2>&1; then
    verdict=stillborn
  elif ctest --test-dir "$scratch/build" -R "$regex" -j"$jobs" --timeout 300 >>"$log" 2>&1; then
    # ctest passes when the regex matched nothing: refuse that as a check.
    if ! ctest --test-dir "$scratch/build" -N -R "$regex" | grep -q "Total Tests: [1-9]"; then
      echo "mutants: $id: no test matches '$regex'" >&2
      verdict=stale
    else
      verdict=survived
    fi
  else
    verdict=killed
  fi
  # Restore, newer than the mutant's objects so ninja recompiles (a ccache hit).
  cp "$orig" "$src"
  touch "$src"
  rm -f "$orig"
  case $verdict in
    killed) killed=$((killed + 1)); echo "killed    $id  ($file; $regex)" ;;
    stillborn) stillborn=$((stillborn + 1)); echo "stillborn $id  ($file: does not build)" ;;
    stale) stale=$((stale + 1)); echo "STALE     $id" ;;
    survived)
      survived=$((survived + 1))
      if [[ "$note" == survives:* ]]; then
        echo "survived  $id  ($file; $note)"
      else
        unexpected=$((unexpected + 1))
        echo "SURVIVED  $id  ($file: no test in '$regex' fails; write one)"
      fi ;;
  esac
done <"$list"
total=$((killed + stillborn + survived))
rate=0
[ "$total" -gt 0 ] && rate=$(( (100 * (killed + stillborn)) / total ))
echo "mutants: $((killed + stillborn)) killed ($stillborn stillborn), $survived survived, $stale stale: ${rate}% of $total (log $log)"
[ "$unexpected" -eq 0 ] && [ "$stale" -eq 0 ]
