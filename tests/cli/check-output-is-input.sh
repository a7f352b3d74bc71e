#!/usr/bin/env bash
# check-output-is-input.sh IBR_SCENE   (run in the fixture folder)
# A conversion asked to write its manifest over its own input (-o list.txt for
# --from-list list.txt, -o transforms.json for --from-transforms transforms.json) fails with
# one error line and leaves the input as it was: ibr never modifies its inputs.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 1 ]] || { echo "usage: check-output-is-input.sh IBR_SCENE" >&2; exit 2; }
ibr_scene=$1
new_scratch
dir=err/output_is_input
rm -rf -- "$dir"
mkdir -p -- "$dir"
cp -r list transforms "$dir"/
for input in "$dir/list/list.txt" "$dir/transforms/transforms.json"; do
  case $input in
    *.txt) mode=--from-list ;;
    *) mode=--from-transforms ;;
  esac
  sum=$(md5sum <"$input")
  run_capture "$scratch" "$ibr_scene" "$mode" "$input" -o "$input"
  expect_rc 1 "$scratch" "$mode $input -o $input"
  [[ $(wc -l <"$scratch/stderr") -eq 1 ]] && grep -q '^ibr-scene: error: ' "$scratch/stderr" ||
    { show "$scratch"; fail "expected one 'ibr-scene: error: ' line"; }
  [[ $(md5sum <"$input") == "$sum" ]] || fail "$input was overwritten"
  no_temp_files "${input%/*}"
  if [[ -n ${IBR_ERRORS_LOG:-} && $mode == --from-list ]]; then  # scripts/errors-doc
    printf '%s\t1\t%s\n' scene.error.output_is_input "$(head -n 1 "$scratch/stderr")" >>"$IBR_ERRORS_LOG"
  fi
done
echo "ok: no conversion writes over its input"
