#!/usr/bin/env bash
# check-stdout.sh IBR_SCENE   (run in the fixture folder)
# `-o -` writes the manifest on stdout (paths relative to the working directory), prints
# nothing on stderr and creates no file.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 1 ]] || { echo "usage: check-stdout.sh IBR_SCENE" >&2; exit 2; }
ibr_scene=$1
new_scratch
run_capture "$scratch" "$ibr_scene" --from-list list/list.txt -o -
expect_rc 0 "$scratch" "--from-list -o -"
[[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "printed on stderr"; }
grep -q '"ibr_scene": 1' "$scratch/stdout" || { show "$scratch"; fail "no manifest on stdout"; }
grep -q '"color": "list/ref0.png"' "$scratch/stdout" || { show "$scratch"; fail "paths not relative to the working directory"; }
[[ ! -e scene.json && ! -e - ]] || fail "a file was created"
n=$(grep -c '"color": "list/ref[0-2].png"' "$scratch/stdout")
[[ $n -eq 3 ]] || { show "$scratch"; fail "expected 3 components on stdout, found $n"; }
echo "ok: -o - writes the manifest on stdout"
