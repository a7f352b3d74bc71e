#!/usr/bin/env bash
# check-readme.sh TOOLS_DIR README: every ```sh block of README runs as written. The blocks run
# in README order, each as one bash script with `set -euo pipefail`, all in one fresh folder (so
# a block uses what the blocks before it wrote) with TOOLS_DIR first on PATH. A block is left
# out only when the line just before its fence is an HTML comment
#   <!-- readme-test: skip (REASON) -->
# (the main job and the test suite themselves, long runs); synopses with placeholders are
# fenced ```text instead, and are not run. Fails naming the block's first line in README and
# showing the end of its output; fails too when fewer than 10 blocks ran (a README whose
# blocks were all skipped or renamed would otherwise pass).
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 2 ]] || { echo "usage: check-readme.sh TOOLS_DIR README" >&2; exit 2; }
tools=$(cd -- "$1" && pwd) readme=$(cd -- "$(dirname -- "$2")" && pwd)/$(basename -- "$2")
new_scratch
mkdir -p "$scratch/run" "$scratch/blocks"

# Split README into blocks/LINE.sh (LINE: the fence's line number); skipped ones are listed.
awk -v dir="$scratch/blocks" '
  /^```/ && inside { inside = 0; close(file); next }
  /^```sh[[:space:]]*$/ && !inside {
    inside = 1
    if (prev ~ /^<!-- readme-test: skip/) { print NR > (dir "/skipped"); file = "/dev/null" }
    else file = sprintf("%s/%06d.sh", dir, NR)
    next
  }
  inside { print > file; next }
  /[^[:space:]]/ { prev = $0 }
' "$readme"

shopt -s nullglob
blocks=("$scratch"/blocks/*.sh)
ran=0
for b in "${blocks[@]}"; do
  line=$((10#$(basename "$b" .sh)))
  (cd "$scratch/run" && PATH="$tools:$PATH" bash -c "set -euo pipefail; source '$b'") \
    >"$scratch/out" 2>&1 </dev/null
  status=$?
  if [[ $status -ne 0 ]]; then
    tail -n 20 "$scratch/out" | sed 's/^/| /' >&2
    fail "$(basename -- "$readme"):$line: the block exits $status: $(head -n 1 "$b")"
  fi
  ran=$((ran + 1))
done
skipped=$(cat "$scratch/blocks/skipped" 2>/dev/null | wc -l)
((ran >= 10)) || fail "only $ran blocks of README ran ($skipped skipped)"
echo "ok: $ran README blocks ran as written ($skipped skipped by a readme-test comment)"
