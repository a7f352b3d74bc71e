#!/usr/bin/env bash
# make-edit-fixtures.sh IBR_CUT IBR_PASTE IBR_RENDER DIR   (ctest fixture "ibr_cli_edit"; run
# in the fixture folder after make-synth-fixtures.sh)
#
# The edit states of the ibr-cut and ibr-paste tests, in DIR (the fixture folder's edit/):
#   cut.json sel.png         ibr-cut -s synth/dining/scene.json --box 40,40,100,90
#                            --save-selection sel.png
#   copy.json                the same with --copy (layer0's masks stay "all")
#   paste.json               ibr-paste of cut.json --name plates (2 layers, active 1)
#   teapot.json native.json  ibr-cut --copy states of other scenes (synth/teapot, the
#                            analytic native/), for "the state was made from scene ..."
#   active_layer_3.json      cut.json with "active_layer": 3 (one layer only)
#   active_layer_negative.json                  ... with "active_layer": -1
#   mask_short.json          copy.json with layer0's ref0 mask "all" -> "rle:AQ" (a run
#                            of 1 pixel, not 160x120)
#   mask_base64.json         copy.json with layer0's ref1 mask "all" -> "rle:@@@"
#   clipboard_base64.json    cut.json with the clipboard's ref0 mask -> "rle:@@@"
#   truncated.json           the first half of cut.json's bytes
#   version_3.json           cut.json with "ibr_state": 3 (a version this build does not read)
#   small.png                an 80x60 render, a --mask of the wrong size
#   zero.png                 a --mask of the view's size that selects no pixel (all zero)
#   initial.png              ibr-render of the initial state (its main view); cut + paste
#                            without a move renders the same (cli.paste.render)
# Needs bash, coreutils and sed only.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

if [[ $# -ne 4 ]]; then
  echo "usage: make-edit-fixtures.sh IBR_CUT IBR_PASTE IBR_RENDER DIR" >&2
  exit 2
fi
ibr_cut=$1
ibr_paste=$2
ibr_render=$3
dir=$4
scene=synth/dining/scene.json
box=40,40,100,90

rm -rf -- "$dir"
mkdir -p -- "$dir" || fail "cannot create $dir"
new_scratch
# run WHAT COMMAND...: exit 0 and nothing printed.
run() {
  local what=$1
  shift
  run_capture "$scratch" "$@"
  expect_rc 0 "$scratch" "$what"
  [[ ! -s $scratch/stdout && ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "$what printed"; }
}
run "ibr-cut" "$ibr_cut" -s "$scene" --box "$box" --save-selection "$dir/sel.png" -o "$dir/cut.json"
run "ibr-cut --copy" "$ibr_cut" -s "$scene" --box "$box" --copy -o "$dir/copy.json"
run "ibr-paste" "$ibr_paste" -s "$scene" -i "$dir/cut.json" --name plates -o "$dir/paste.json"
run "ibr-cut teapot" "$ibr_cut" -s synth/teapot/scene.json --box "$box" --copy -o "$dir/teapot.json"
run "ibr-cut native" "$ibr_cut" -s native/scene.json --box "$box" --copy -o "$dir/native.json"
run "ibr-render --width 80" "$ibr_render" -s "$scene" --width 80 -o "$dir/small.png"
run "ibr-cut --allow-empty" "$ibr_cut" -s "$scene" --box 10.1,10.1,10.2,10.2 --allow-empty \
  --save-selection "$dir/zero.png" -o "$dir/empty.json"
run "ibr-render" "$ibr_render" -s "$scene" -o "$dir/initial.png"

cd -- "$dir" || fail "cannot enter $dir"
sed 's/^  "active_layer": 0,$/  "active_layer": 3,/' cut.json >active_layer_3.json
sed 's/^  "active_layer": 0,$/  "active_layer": -1,/' cut.json >active_layer_negative.json
# Only the layers section ("layers" .. "render"; keys are sorted) of copy.json has "all" masks
# (one sublayer); its clipboard's masks are "rle:".
sed '/^  "layers": /,/^  "render": / s/"ref0": "all"/"ref0": "rle:AQ"/' copy.json >mask_short.json
sed '/^  "layers": /,/^  "render": / s/"ref1": "all"/"ref1": "rle:@@@"/' copy.json >mask_base64.json
sed '/^  "clipboard": /,/^  "components": / s/"ref0": "rle:[^"]*"/"ref0": "rle:@@@"/' cut.json \
  >clipboard_base64.json
head -c $(($(stat -c %s cut.json) / 2)) cut.json >truncated.json
sed 's/"ibr_state": 1,/"ibr_state": 3,/' cut.json >version_3.json

# Sanity: the states are what the tests expect, and the edits above changed what they meant to.
count() {
  local n
  n=$(grep -c -- "$1" "$2" || true)
  [[ $n -eq $3 ]] || fail "$dir/$2 has '$1' $n times, not $3"
}
count '"all"' copy.json 2
count '"all"' cut.json 0
count '"ibr_state": 1' paste.json 1
count '"name": "plates"' paste.json 1
count '^  "active_layer": 1,$' paste.json 1
count '"clipboard": null' cut.json 0
count '^  "active_layer": 3,$' active_layer_3.json 1
count '^  "active_layer": -1,$' active_layer_negative.json 1
count '"rle:AQ"' mask_short.json 1
count '"all"' mask_short.json 1
count '"rle:@@@"' mask_base64.json 1
count '"rle:@@@"' clipboard_base64.json 1
count '"ibr_state": 3,' version_3.json 1
[[ $(png_info small.png) == "80 60 "* ]] || fail "$dir/small.png is not 80x60"
[[ $(png_info sel.png) == "160 120 "* ]] || fail "$dir/sel.png is not 160x120"
[[ $(png_info initial.png) == "160 120 8 6" ]] || fail "$dir/initial.png is not a 160x120 RGBA PNG"
no_temp_files .
echo "make-edit-fixtures: wrote $dir"
