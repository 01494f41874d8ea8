#!/usr/bin/env bash
# tests/cli/help_cli_test.sh — every `skyisle` command's --help stands on its own:
# it shows an example invocation and cites only what a reader of the repository
# has (the paper's sections, the README, docs/), never an outside spec file.
# Subcommands are discovered from the "Subcommands:" block of each --help, so a
# command added later is checked without editing this file.
# usage: help_cli_test.sh SKYISLE_BIN
set -uo pipefail
bin=$1
failures=0
checked=0
check() {  # check "sub command words"
  local words=$1 out
  # shellcheck disable=SC2086
  out=$("$bin" $words --help 2>&1) || { echo "FAIL: skyisle $words --help exited $?"; failures=$((failures + 1)); return; }
  checked=$((checked + 1))
  if ! grep -Eq "Example|e\.g\. skyisle" <<<"$out"; then
    echo "FAIL: skyisle $words --help has no example"
    failures=$((failures + 1))
  fi
  if grep -Eq "SPEC|ARCHITECTURE\.md|acceptance" <<<"$out"; then
    echo "FAIL: skyisle $words --help cites a document the repository does not hold"
    failures=$((failures + 1))
  fi
  # The names listed under "Subcommands:" (two-space indent, then the name).
  local subs
  subs=$(awk '/^Subcommands:/{on=1; next} on && /^  [a-z]/{print $1} on && /^[^ ]/{on=0}' <<<"$out")
  for s in $subs; do check "${words:+$words }$s"; done
}
check ""
[ "$checked" -ge 15 ] || { echo "FAIL: only $checked commands found (subcommand discovery broken?)"; exit 1; }
[ "$failures" = 0 ] || exit 1
echo "help: $checked commands, each with an example"
