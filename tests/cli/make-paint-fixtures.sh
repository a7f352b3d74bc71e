#!/usr/bin/env bash
# make-paint-fixtures.sh IBR_VIEW IBR_RENDER IBR_CUT DIR   (ctest fixture "ibr_cli_paint"; run
# in the fixture folder after make-synth-fixtures.sh)
#
# The data of the ibr-paint and ibr-relight tests, in DIR (the fixture folder's paint/); the
# scene is synth/teapot (2 components of 160x120, range depth, the teapot on a checkered floor
# before a wall):
#   small.json       a display camera file: a look-at camera near ref0's, 80x60
#   views.json       a state of synth/teapot with three display views: "main" (active, ref0's
#                    camera), "side" (ibr-view add side --from main, then orbit 25,5: the
#                    view's top-right and bottom-left corners are holes, nothing is rendered
#                    there) and "small" (small.json)
#   main.png side.png  ibr-render of views.json, views main and side: the unpainted renders
#   box.png          ibr-cut --save-selection of --box 60,55,100,80 (on the teapot's body in
#                    main): a 160x120 gray PNG, 255 inside, for --stencil and --mask
#   ops/             broken --ops files: syntax.json (a missing comma on line 2),
#                    bad_brush.json (its op [1] has "brush": -1), unknown_op.json ([1] is
#                    "spray"), unknown_field.json ([0] has "colour"), line_one_point.json,
#                    bad_color.json ([0].color "red"), zero_radius.json (an ellipse of rx 0),
#                    truncated.json (cut inside [1])
# Needs bash, coreutils and sed only.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

if [[ $# -ne 4 ]]; then
  echo "usage: make-paint-fixtures.sh IBR_VIEW IBR_RENDER IBR_CUT DIR" >&2
  exit 2
fi
ibr_view=$1
ibr_render=$2
ibr_cut=$3
dir=$4
teapot=synth/teapot/scene.json

rm -rf -- "$dir"
mkdir -p -- "$dir/ops" || fail "cannot create $dir"
new_scratch
# run WHAT COMMAND...: exit 0 and nothing printed.
run() {
  local what=$1
  shift
  run_capture "$scratch" "$@"
  expect_rc 0 "$scratch" "$what"
  [[ ! -s $scratch/stdout && ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "$what printed"; }
}

# --- display views ---------------------------------------------------------------------------
printf '{\n  "look_at": {"eye": [0.12, 2.3, 5], "target": [0.12, 0.82, 0.22], "up": [0, 1, 0], "fov_deg": 50},\n  "width": 80,\n  "height": 60\n}\n' \
  >"$dir/small.json"
run "ibr-view add side" "$ibr_view" -s "$teapot" -o "$scratch/v1.json" add side --from main
run "ibr-view orbit" "$ibr_view" -s "$teapot" -i "$scratch/v1.json" -o "$scratch/v2.json" \
  --view side orbit 25,5
run "ibr-view add small" "$ibr_view" -s "$teapot" -i "$scratch/v2.json" -o "$dir/views.json" \
  add small --camera "$dir/small.json"
run "ibr-render main" "$ibr_render" -s "$teapot" -i "$dir/views.json" -o "$dir/main.png" -q
run "ibr-render side" "$ibr_render" -s "$teapot" -i "$dir/views.json" --view side \
  -o "$dir/side.png" -q
run "ibr-cut --save-selection" "$ibr_cut" -s "$teapot" --box 60,55,100,80 --copy \
  --save-selection "$dir/box.png" -o "$scratch/cut.json"

# --- broken ops files ------------------------------------------------------------------------
printf '[{"op": "box", "box": [60, 55, 100, 80]},\n {"op": "stroke" "points": [[70, 60]]}]\n' \
  >"$dir/ops/syntax.json"
printf '[{"op": "box", "box": [60, 55, 100, 80]},\n {"op": "stroke", "points": [[70, 60]], "brush": -1}]\n' \
  >"$dir/ops/bad_brush.json"
printf '[{"op": "box", "box": [60, 55, 100, 80]},\n {"op": "spray", "points": [[70, 60]]}]\n' \
  >"$dir/ops/unknown_op.json"
printf '[{"op": "box", "box": [60, 55, 100, 80], "colour": "#00ff00"}]\n' >"$dir/ops/unknown_field.json"
printf '[{"op": "line", "points": [[70, 60]]}]\n' >"$dir/ops/line_one_point.json"
printf '[{"op": "box", "box": [60, 55, 100, 80], "color": "red"}]\n' >"$dir/ops/bad_color.json"
printf '[{"op": "ellipse", "ellipse": [80, 65, 0, 10]}]\n' >"$dir/ops/zero_radius.json"
# A file cut short inside its second operation.
printf '[{"op": "box", "box": [60, 55, 100, 80]},\n {"op": "stroke", "poi' >"$dir/ops/truncated.json"

# Sanity: the state and images are what the tests expect.
[[ $(grep -c '"name": "\(main\|side\|small\)"' "$dir/views.json") -eq 3 ]] ||
  fail "$dir/views.json: not the views main, side and small"
[[ $(sed -n -E 's/^  "active_view": "(.*)",?$/\1/p' "$dir/views.json") == main ]] ||
  fail "$dir/views.json: main is not the active view"
for f in main side box; do
  [[ $(png_info "$dir/$f.png") == "160 120 "* ]] || fail "$dir/$f.png is not 160x120"
done
cmp -s -- "$dir/main.png" "$dir/side.png" && fail "$dir: the side view renders as main"
no_temp_files "$dir"
echo "make-paint-fixtures: wrote $dir"
