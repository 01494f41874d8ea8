#!/usr/bin/env bash
# `skyisle experiment` under mpirun (docs/distributed.md), on localhost:
#  1. `mpirun --oversubscribe -np 2` gives the same REPORT.md and plots as
#     `--jobs 1` in one process (apart from the training wall times);
#  2. a rank killed mid-plan (SIGKILL) takes the job down; relaunching with
#     --resume completes the plan, and its report is again the same.
# usage: test_experiment_mpi.sh SKYISLE MPIRUN PLAN SETTING WORKDIR
set -euo pipefail
exe=$1 mpirun=$2 plan=$3 setting=$4 work=$5
# OpenMPI refuses to start as root without these (CI runs as root).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Localhost only: no probing of other interfaces.
export OMPI_MCA_btl=self,vader,tcp OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
run() {   # run LOG CMD...: output to LOG, shown on failure
  local log=$1; shift
  if ! "$@" >"$log" 2>&1; then cat "$log" >&2; fail "$* exited non-zero"; fi
}
# The report without what may differ: the command line and the wall-time column.
normalized() {
  sed -E -e '/^```sh$/,/^```$/d' -e 's/^(\| [^|]+__s[0-9]+ \| [^|]+ \| )[^|]+ \|/\1WALL |/' "$1/REPORT.md"
}
same_report() {   # same_report DIR_A DIR_B
  if ! diff <(normalized "$1") <(normalized "$2") >"$work/diff.txt"; then
    cat "$work/diff.txt" >&2
    fail "REPORT.md of $2 differs from $1"
  fi
  grep -q missing "$2/REPORT.md" && fail "$2/REPORT.md lists runs without evaluation"
  local n=0
  for png in "$1"/*.png; do
    cmp -s "$png" "$2/$(basename "$png")" || fail "plot $(basename "$png") differs between $1 and $2"
    n=$((n + 1))
  done
  [ "$n" -ge 2 ] || fail "expected at least 2 plots in $1, found $n"
}
common=(experiment "$plan" --setting "$setting" --budget smoke)

echo "== single process, --jobs 1"
run "$work/single.log" "$exe" "${common[@]}" --jobs 1 --out "$work/single"
echo "== mpirun -np 2"
run "$work/mpi.log" "$mpirun" --oversubscribe -np 2 "$exe" "${common[@]}" --out "$work/mpi"
grep -q "mpi: 2 ranks" "$work/mpi.log" || { cat "$work/mpi.log"; fail "the job did not run on 2 MPI ranks"; }
grep -q "^rank 1: " "$work/mpi.log" || { cat "$work/mpi.log"; fail "rank 1 ran no run"; }
same_report "$work/single" "$work/mpi"
echo "mpirun -np 2 report == --jobs 1 report"

echo "== mpirun -np 2, rank 1 killed mid-plan"
"$mpirun" --oversubscribe -np 2 "$exe" "${common[@]}" --out "$work/killed" >"$work/killed.log" 2>&1 &
mpi_pid=$!
rank1=""
for _ in $(seq 1 1200); do   # up to 10 minutes
  # The moment: one run evaluated, rank 1 training its next one.
  if compgen -G "$work/killed/runs/*/eval_*.json" >/dev/null && grep -q "^rank 1: .*training" "$work/killed.log"; then
    for p in $(pgrep -P "$mpi_pid" || true); do
      if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then rank1=$p; fi
    done
    [ -n "$rank1" ] && break
  fi
  kill -0 "$mpi_pid" 2>/dev/null || break
  sleep 0.5
done
[ -n "$rank1" ] || { cat "$work/killed.log"; fail "never saw rank 1 training"; }
kill -KILL "$rank1" 2>/dev/null || fail "rank 1 (pid $rank1) ended before it could be killed"
if wait "$mpi_pid"; then fail "mpirun exited 0 although rank 1 was killed"; fi
# No run may go on writing after the job died (children die with their rank).
for _ in $(seq 1 60); do
  pgrep -f -- "$work/killed/runs/" >/dev/null || break
  sleep 0.5
done
pgrep -f -- "$work/killed/runs/" >/dev/null && fail "runs of the killed job are still running"
# A run is finished when its last evaluation (against the rule expert, the last
# of the plan's eval_blue list) is written; compgen fails when there is none yet.
done_before=$( (compgen -G "$work/killed/runs/*/eval_rule.json" || true) | wc -l)
total=$(ls -d "$work/single/runs"/*/ | wc -l)
echo "killed with $done_before of $total runs finished"
[ "$done_before" -lt "$total" ] || fail "the plan had finished before the kill; nothing to resume"
run "$work/resume.log" "$mpirun" --oversubscribe -np 2 "$exe" "${common[@]}" --out "$work/killed" --resume
# Rank 0 deals out only the unfinished runs.
grep -q "mpi: 2 ranks, $((total - done_before)) of $total runs to do" "$work/resume.log" ||
  { cat "$work/resume.log"; fail "--resume did not skip exactly the $done_before finished runs"; }
same_report "$work/single" "$work/killed"
echo "killed + --resume report == --jobs 1 report"
echo "PASS"
