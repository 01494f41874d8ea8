# tests/cli/cli_lib.sh — sourced by the CLI test scripts called as
# SCRIPT SKYISLE_BIN SOURCE_DIR WORKDIR CASE: sets bin, src, work and case,
# starts in an empty WORKDIR, and defines fail and run.
set -uo pipefail
bin=$1; src=$2; work=$3; case=$4
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail() { echo "FAIL ($case): $*"; exit 1; }
# run CODE command...: the exit status must be CODE (stdout in out.txt, stderr in err.txt).
run() {
  local want=$1; shift
  "$@" > out.txt 2> err.txt
  local rc=$?
  [ "$rc" = "$want" ] || fail "exit $rc (want $want) for: $* ($(cat err.txt) $(cat out.txt))"
}
