#!/usr/bin/env bash
# check-sanitizers.sh CANARY MODE REPORT       (IBR_SANITIZE builds: ctest sanitize.*)
# check-sanitizers.sh --tools TOOL...
#
# The first form runs the canary (tests/sanitize/canary.cpp) in MODE with the environment of
# the suite (scripts/test-sanitize's ASAN_OPTIONS, UBSAN_OPTIONS, LSAN_OPTIONS, suppressions
# included) and passes only if it exits non-zero with REPORT (a fixed string, e.g.
# "AddressSanitizer: heap-buffer-overflow") on stderr; MODE "clean" (REPORT "none") must exit 0
# with nothing on stderr. The second form checks that every TOOL has the AddressSanitizer
# runtime linked in: with ASAN_OPTIONS=help=1 it lists the runtime's flags ("Available flags
# for AddressSanitizer") before doing its work (--version).
set -uo pipefail
source "$(dirname -- "$0")/../cli/lib.sh"
new_scratch

if [[ ${1-} == --tools ]]; then
  shift
  [[ $# -ge 1 ]] || fail "no tools given"
  for tool in "$@"; do
    ASAN_OPTIONS=help=1 "$tool" --version >"$scratch/stdout" 2>"$scratch/stderr" </dev/null
    grep -qF "Available flags for AddressSanitizer" "$scratch/stderr" ||
      fail "$tool: no AddressSanitizer runtime (ASAN_OPTIONS=help=1 listed no flags)"
  done
  echo "ok: $# tools built with AddressSanitizer"
  exit 0
fi

[[ $# -eq 3 ]] || { echo "usage: check-sanitizers.sh CANARY MODE REPORT | --tools TOOL..." >&2; exit 2; }
canary=$1 mode=$2 report=$3
run_capture "$scratch" "$canary" "$mode"
if [[ $mode == clean ]]; then
  expect_rc 0 "$scratch" "canary clean"
  [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "canary clean: printed on stderr"; }
  echo "ok: clean run, no report"
  exit 0
fi
((rc != 0)) || { show "$scratch" >&2; fail "canary $mode: exit status 0: the fault was not reported"; }
grep -qF -- "$report" "$scratch/stderr" ||
  { show "$scratch" >&2; fail "canary $mode: exit status $rc without '$report' on stderr"; }
echo "ok: canary $mode: exit status $rc, '$report'"
