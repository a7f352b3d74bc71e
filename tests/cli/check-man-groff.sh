#!/usr/bin/env bash
# check-man-groff.sh MAN_DIR
# Runs `groff -man -ww -z` on every MAN_DIR/*.1 page; any warning or error fails the test.
# Exits 77 (skipped) when groff is not installed.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 1 ]] || { echo "usage: check-man-groff.sh MAN_DIR" >&2; exit 2; }
if ! command -v groff >/dev/null 2>&1; then
  echo "groff not installed: skipped"
  exit 77
fi
shopt -s nullglob
pages=("$1"/*.1)
[[ ${#pages[@]} -gt 0 ]] || fail "no man page in $1"
bad=0
for page in "${pages[@]}"; do
  msgs=$(LC_ALL=C groff -man -ww -z "$page" 2>&1 >/dev/null)
  if [[ $? -ne 0 || -n $msgs ]]; then
    echo "$page:" >&2
    sed 's/^/  /' <<<"$msgs" >&2
    bad=1
  fi
done
[[ $bad -eq 0 ]] || fail "groff reported problems"
echo "ok: ${#pages[@]} man pages clean"
