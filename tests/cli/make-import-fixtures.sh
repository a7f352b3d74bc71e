#!/usr/bin/env bash
# make-import-fixtures.sh IBR_IMPORT IBR_CUT IBR_PASTE IBR_LAYER DIR   (ctest fixture
# "ibr_cli_import"; run in the fixture folder after make-synth-fixtures.sh)
#
# The data of the ibr-import tests, in DIR (the fixture folder's import/); the base scene is
# synth/dining, the imported one synth/teapot (both 2 components of 160x120):
#   teapot_edit.json     an edited state of synth/teapot: ibr-cut --box 40,40,100,90, ibr-paste
#                        --name spout (active), ibr-layer move --translate 0.2,0,0, ibr-layer
#                        dim on; 2 layers (layer0, spout), a clipboard, "dim_inactive": true
#   moved/state.json     ibr-import of a copy of synth/teapot in moved/teapot, whose folder
#                        was then renamed moved/away: the imported scene is missing
#   changed/state.json   ibr-import of a copy of synth/teapot in changed/teapot, whose
#                        ref0_depth.exr was then replaced by ref1_depth.exr: its
#                        fingerprint changed (a manifest reformatted would not change it)
#   yards/scene.json     a copy of synth/teapot with "units": "yd" (no known conversion to m)
# Needs bash, coreutils and sed only.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

if [[ $# -ne 5 ]]; then
  echo "usage: make-import-fixtures.sh IBR_IMPORT IBR_CUT IBR_PASTE IBR_LAYER DIR" >&2
  exit 2
fi
ibr_import=$1
ibr_cut=$2
ibr_paste=$3
ibr_layer=$4
dir=$5
base=synth/dining/scene.json
teapot=synth/teapot/scene.json

rm -rf -- "$dir"
mkdir -p -- "$dir/moved" "$dir/changed" "$dir/yards" || fail "cannot create $dir"
new_scratch
# run WHAT COMMAND...: exit 0 and nothing printed.
run() {
  local what=$1
  shift
  run_capture "$scratch" "$@"
  expect_rc 0 "$scratch" "$what"
  [[ ! -s $scratch/stdout && ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "$what printed"; }
}

# --- an edited state of the teapot -----------------------------------------------------------
run "ibr-cut teapot" "$ibr_cut" -s "$teapot" --box 40,40,100,90 -o "$scratch/cut.json"
run "ibr-paste teapot" "$ibr_paste" -s "$teapot" -i "$scratch/cut.json" --name spout \
  -o "$scratch/paste.json"
run "ibr-layer move" "$ibr_layer" -s "$teapot" -i "$scratch/paste.json" -o "$scratch/moved.json" \
  move --translate 0.2,0,0
run "ibr-layer dim" "$ibr_layer" -s "$teapot" -i "$scratch/moved.json" \
  -o "$dir/teapot_edit.json" dim on

# --- states whose imported scene moved away or changed ---------------------------------------
for case in moved changed; do
  mkdir -p -- "$dir/$case/teapot"
  cp -- synth/teapot/* "$dir/$case/teapot/" || fail "cannot copy synth/teapot"
  run "ibr-import ($case)" "$ibr_import" -s "$base" --from "$dir/$case/teapot/scene.json" \
    -o "$dir/$case/state.json"
done
mv -- "$dir/moved/teapot" "$dir/moved/away" || fail "cannot rename $dir/moved/teapot"
cp -- "$dir/changed/teapot/ref1_depth.exr" "$dir/changed/teapot/ref0_depth.exr" ||
  fail "cannot replace $dir/changed/teapot/ref0_depth.exr"

# --- a scene in units ibr cannot convert -----------------------------------------------------
cp -- synth/teapot/* "$dir/yards/" || fail "cannot copy synth/teapot"
sed 's/"units": "m"/"units": "yd"/' "$teapot" >"$dir/yards/scene.json"

# Sanity: the states are what the tests expect.
count() {
  local n
  n=$(grep -c -- "$1" "$2" || true)
  [[ $n -eq $3 ]] || fail "$2 has '$1' $n times, not $3"
}
count '"name": "spout"' "$dir/teapot_edit.json" 1
count '^  "active_layer": 1,$' "$dir/teapot_edit.json" 1
count '"dim_inactive": true' "$dir/teapot_edit.json" 1
count '"clipboard": null' "$dir/teapot_edit.json" 0
count '"path": "teapot/scene.json"' "$dir/moved/state.json" 1
count '"path": "teapot/scene.json"' "$dir/changed/state.json" 1
[[ ! -e $dir/moved/teapot && -s $dir/moved/away/scene.json ]] || fail "$dir/moved: the scene did not move"
cmp -s -- "$dir/changed/teapot/ref0_depth.exr" synth/teapot/ref0_depth.exr &&
  fail "$dir/changed: the depth file did not change"
count '"units": "yd"' "$dir/yards/scene.json" 1
no_temp_files "$dir"
echo "make-import-fixtures: wrote $dir"
