#!/usr/bin/env bash
# check-paint.sh IBR_PAINT IBR_RELIGHT IBR_RENDER IBR_INFO CASE   (run in the fixture folder,
# after make-synth-fixtures.sh and make-paint-fixtures.sh; the scene is synth/teapot, 2
# components of 160x120; paint/views.json has the display views main (active), side (main
# orbited 25,5) and small (80x60); paint/main.png, paint/side.png are its unpainted renders)
#
# The paint lives in the state's sublayers ("paint": component -> mask ";" base64 float32
# r, g, b per painted pixel, lib/state/paint.hpp); these cases read it with base64 and od.
# ibr-paint cases (ctest cli.paint.CASE):
#   holds             a box painted in main (--color 0,0.8,0, linear): the state has paint, every
#                     painted color is the paint color, as many painted pixels as --stats hits;
#                     the render from side differs from the unpainted one and shows the paint
#                     (an --eyedrop in side inside the box, then a stroke on the floor, paints
#                     the paint color again); ibr-info -i reads the painted state
#   erase_restores    --erase-paint with the same box: no "paint" key left, the state's bytes,
#                     and the renders from main and side byte-identical to the unpainted ones;
#                     --erase-paint --mask of the box's selection PNG the same; a smaller box
#                     leaves fewer painted pixels
#   eraser_ops        an --ops file that paints a stroke and then erases it gives the input
#                     state's bytes (from the unpainted and from a painted state)
#   ops_and_cmdline   the same box via --box, --ops and --mask (of its selection PNG; also as
#                     --stencil, its deprecated spelling, which warns once) gives
#                     the same bytes, also through pipes; a stroke likewise; --eyedrop inside a
#                     painted box then a stroke elsewhere paints the picked color (whatever
#                     --color says), wherever --eyedrop stands on the command line, and the
#                     same as the ops [eyedrop, stroke]
#   whole             --whole paints more than the box alone, as many pixels as its hits, and
#                     --erase-paint --whole with the same box leaves less paint than the box
#                     alone, at most a tenth
#   bucket            an --outline ellipse, then a bucket fill inside it (a second command, or
#                     one --ops list): the fill adds paint, and all paint stays within a filled
#                     ellipse slightly larger than the outline, while the same bucket without
#                     the outline leaks far beyond
#   deterministic     the same paint and relight commands twice give the same bytes (state,
#                     --save-canvas, --save-normals), and LP_NUM_THREADS=1 the same
#   inputs_unchanged  the -i state, the scene's files, the --ops file and the --mask
#                     image keep their md5sums after paints, erases, relights and failed runs,
#                     and a failed run leaves an existing output as it was
#   stats             --stats prints one JSON line on stderr (ibr-paint: selected_pixels,
#                     pixels_tested, hits, triangles_drawn, ms; ibr-relight: touched_pixels,
#                     hits, triangles_drawn, ms), hits > 0, and the same state as without
# ibr-relight cases (ctest cli.relight.NAME runs CASE relight_NAME):
#   relight_add_subtract  --add then --subtract with identical parameters (a colored light,
#                     --direction-from on the teapot, a stroke): the painted pixels are those
#                     of a --brightness 0 run (whose colors are the reference colors exactly and
#                     whose render is the unpainted one) and their colors agree with them within
#                     1e-5; the renders equal the unpainted ones; a single --add render differs
#   relight_formula   on the floor (normal +y) c + w (n.d)^e l: the change is w l for d = +y,
#                     nothing for d = -y (the bytes of a --brightness 0 run), w l / 4 for d at
#                     60 degrees and e = 2, w l for e = 0, -w l for --subtract, w c for a black
#                     light; two identical strokes compound (2 w l), a stroke over itself
#                     lights once
#   relight_save_normals  --save-normals writes an EXR (channels R, G, B) of the display
#                     view's size (160x120 for main, 80x60 for small) and the state as well
# shellcheck disable=SC2054  # (commas inside the arrays of arguments are the tools' syntax)
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 5 ]] || { echo "usage: check-paint.sh IBR_PAINT IBR_RELIGHT IBR_RENDER IBR_INFO CASE" >&2; exit 2; }
ibr_paint=$1
ibr_relight=$2
ibr_render=$3
ibr_info=$4
case=$5
scene=synth/teapot/scene.json
views=paint/views.json
box=60,55,100,80        # on the teapot's body in main (1000 pixel centers); paint/box.png
green=0,0.8,0           # the paint color (linear)
floor=2,100,30,118      # a box on the floor only, in main
npix=$((160 * 120))
dir=out/paint-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

# ok BIN ARGS...: runs BIN ARGS...; exit 0, nothing on stderr (unless ARGS hold --stats: it is
# kept in $scratch/stderr) and nothing on stdout (unless ARGS hold "-o -" or BIN is ibr-info:
# it is kept in $scratch/stdout).
ok() {
  local bin=$1
  shift
  run_capture "$scratch" "$bin" "$@"
  expect_rc 0 "$scratch" "$(basename -- "$bin") $*"
  if [[ " $* " != *" -o - "* && $bin != "$ibr_info" && -s $scratch/stdout ]]; then
    show "$scratch" >&2
    fail "$(basename -- "$bin") $*: printed on stdout"
  fi
  if [[ " $* " != *" --stats "* && -s $scratch/stderr ]]; then
    show "$scratch" >&2
    fail "$(basename -- "$bin") $*: printed on stderr"
  fi
}
paint() { ok "$ibr_paint" -s "$scene" "$@"; }
relight() { ok "$ibr_relight" -s "$scene" "$@"; }
render() { ok "$ibr_render" -s "$scene" "$@"; }
same() {  # FILE FILE WHAT: byte-identical
  cmp -- "$1" "$2" >&2 || fail "$3: $1 and $2 differ"
}
differ() {  # FILE FILE WHAT
  if cmp -s -- "$1" "$2"; then fail "$3: $1 and $2 are the same"; fi
}
# stat KEY: an integer counter of the last --stats run.
stat() {
  local v
  v=$(json_int "$scratch/stderr" "$1")
  [[ -n $v ]] || { show "$scratch" >&2; fail "--stats: no \"$1\""; }
  echo "$v"
}

# --- reading paint -----------------------------------------------------------------------------
# paint_texts FILE: "COMPONENT MASK COLORS" for each paint entry of the state (every layer and
# sublayer, in file order). Mask lines never hold a ";".
paint_texts() {
  sed -n -E 's/^ +"([^"]+)": "(all|rle:[^";]*);([^"]*)",?$/\1 \2 \3/p' -- "$1"
}
# paint_masks FILE: "COMPONENT MASK" for each paint entry.
paint_masks() { paint_texts "$1" | cut -d ' ' -f 1,2; }
# paint_pixels FILE COMPONENT: the paint colors of COMPONENT (its only paint entry), "r g b"
# a line, in row-major order of the painted pixels.
paint_pixels() {
  local t
  t=$(paint_texts "$1" | awk -v k="$2" '$1 == k { print $3 }')
  [[ -n $t && $t != *$'\n'* ]] || fail "$1: not one paint entry of $2"
  while ((${#t} % 4)); do t+='='; done
  printf '%s' "$t" | base64 -d | od -An -v -tf4 -w12
}
# paint_components FILE: the components with paint, one a line.
paint_components() { paint_texts "$1" | cut -d ' ' -f 1 | sort -u; }
# painted FILE: the number of painted pixels, all entries; checks that each entry holds one
# color per painted pixel.
painted() {
  local comp mask n=0 k m
  while read -r comp mask _; do
    k=$(mask_count "$mask" "$npix")
    m=$(paint_pixels "$1" "$comp" | wc -l)
    [[ $k -eq $m ]] || fail "$1: paint of $comp: $k painted pixels but $m colors"
    n=$((n + k))
  done < <(paint_texts "$1")
  echo "$n"
}
# all_near FILE R,G,B TOL: FILE has paint, and every paint color is within TOL of R,G,B.
all_near() {
  local comp bad
  [[ -n $(paint_texts "$1") ]] || fail "$1: no paint"
  for comp in $(paint_components "$1"); do
    bad=$(paint_pixels "$1" "$comp" | awk -v want="$2" -v tol="$3" '
      BEGIN { split(want, w, ",") }
      { for (c = 1; c <= 3; c++) { d = $c - w[c]; if (d < 0) d = -d; if (d > tol) { print NR ": " $0; exit } } }')
    [[ -z $bad ]] || fail "$1: paint of $comp, pixel $bad, is not $2 (within $3)"
  done
}
# changed A B MODE DR,DG,DB TOL: A and B have paint on the same pixels, and for each color a of
# A and b of B: b - a = D (MODE add), b = a (1 + D) (MODE scale), or b - a = k D with the same
# k for the three channels (MODE ratio: (b - a) / D agree within TOL), within TOL.
changed() {
  local comp bad
  [[ -n $(paint_texts "$1") ]] || fail "$1: no paint"
  [[ $(paint_masks "$1") == "$(paint_masks "$2")" ]] || fail "$2 is painted on other pixels than $1"
  for comp in $(paint_components "$1"); do
    bad=$(paste -d ' ' <(paint_pixels "$1" "$comp") <(paint_pixels "$2" "$comp") |
      awk -v mode="$3" -v want="$4" -v tol="$5" '
        BEGIN { split(want, w, ",") }
        {
          for (c = 1; c <= 3; c++) {
            if (mode == "add") e = $(c + 3) - $c - w[c]
            else if (mode == "scale") e = $(c + 3) - $c * (1 + w[c])
            else e = ($(c + 3) - $c) / w[c] - ($4 - $1) / w[1]
            if (e < 0) e = -e
            if (e > tol) { print NR ": " $0; exit }
          }
        }')
    [[ -z $bad ]] || fail "$2 vs $1, $comp pixel $bad: not $3 $4 (within $5)"
  done
}
# light_factors A B D: (b - a) / D of the red channel of each painted pixel (A and B as for
# changed), one a line, component after component.
light_factors() {
  local comp
  for comp in $(paint_components "$1"); do
    paste -d ' ' <(paint_pixels "$1" "$comp") <(paint_pixels "$2" "$comp") |
      awk -v d="$3" '{ printf "%.9g\n", ($4 - $1) / d }'
  done
}
# mask_bits TEXT: the mask as a line of $npix "0"/"1" characters.
mask_bits() {
  local enc v=0 sh=0 x runs=()
  case $1 in
    all | none) awk -v n="$npix" -v b="$([[ $1 == all ]] && echo 1 || echo 0)" \
      'BEGIN { s = ""; for (i = 0; i < n; i++) s = s b; print s }'; return ;;
    rle:*) enc=${1#rle:} ;;
    *) fail "not a mask: $1" ;;
  esac
  while ((${#enc} % 4)); do enc+='='; done
  for x in $(printf '%s' "$enc" | base64 -d | od -An -v -tu1); do
    v=$((v | ((x & 127) << sh)))
    if ((x < 128)); then runs+=("$v"); v=0 sh=0; else sh=$((sh + 7)); fi
  done
  printf '%s\n' "${runs[@]}" | awk -v n="$npix" '
    { for (i = 0; i < $1; i++) s = s (NR % 2 ? "0" : "1") }
    END { if (length(s) != n) exit 1; print s }' || fail "mask $1 does not cover $npix pixels"
}
# paint_within A B: every pixel painted in A is painted in B (each component).
paint_within() {
  local comp ma mb
  for comp in $(paint_components "$1"); do
    ma=$(paint_masks "$1" | awk -v k="$comp" '$1 == k { print $2 }')
    mb=$(paint_masks "$2" | awk -v k="$comp" '$1 == k { print $2 }')
    [[ -n $mb ]] || fail "$1 paints $comp, $2 does not"
    awk -v a="$(mask_bits "$ma")" -v b="$(mask_bits "$mb")" 'BEGIN {
      for (i = 1; i <= length(a); i++) if (substr(a, i, 1) == "1" && substr(b, i, 1) != "1") exit 1
    }' || fail "$1 paints pixels of $comp that $2 does not"
  done
}
# exr_size FILE: "WIDTH HEIGHT" of an OpenEXR file's dataWindow (a box2i header attribute:
# "dataWindow\0box2i\0", a 4-byte size, then xmin, ymin, xmax, ymax as little-endian int32).
exr_size() {
  local off
  off=$(grep -abo 'dataWindow' -- "$1" | head -n 1 | cut -d: -f1)
  [[ -n $off ]] || fail "$1: no dataWindow"
  od -An -v -td4 -j $((off + 21)) -N 16 -- "$1" | awk '{ print $3 - $1 + 1, $4 - $2 + 1 }'
}
no_paint() {  # FILE
  if grep -q '"paint"' -- "$1"; then fail "$1 still has a \"paint\" key"; fi
}

case $case in
  holds)
    paint -i "$views" --box "$box" --color "$green" --stats -o "$dir/box.json"
    hits=$(stat hits)
    [[ $(stat selected_pixels) -eq 1000 ]] || fail "--box $box: selected_pixels $(stat selected_pixels), expected 40x25"
    ((hits >= 1000)) || fail "--box $box: $hits hits, expected at least the 1000 of ref0"
    grep -q '"paint": {' "$dir/box.json" || fail "box.json: no \"paint\""
    [[ $(paint_components "$dir/box.json" | tr '\n' ' ') == "ref0 ref1 " ]] ||
      fail "box.json: paint of $(paint_components "$dir/box.json" | tr '\n' ' '), expected ref0 and ref1"
    [[ $(painted "$dir/box.json") -eq $hits ]] || fail "box.json: $(painted "$dir/box.json") painted pixels, $hits hits"
    all_near "$dir/box.json" "$green" 1e-6
    # Masks, views and everything but the paint as they were.
    sed '/^ *"paint": {$/,/^ *},$/d' "$dir/box.json" >"$scratch/unpainted.json"
    same "$scratch/unpainted.json" "$views" "box.json without its paint"
    render -i "$dir/box.json" -o "$dir/main.png"
    differ "$dir/main.png" paint/main.png "the painted render from main"
    render -i "$dir/box.json" --view side -o "$dir/side.png"
    differ "$dir/side.png" paint/side.png "the painted render from side"
    # side shows the paint at (80, 65): pick it there, paint the floor with it.
    paint -i "$dir/box.json" --view side --eyedrop 80,65 --stroke 80,110 --brush 3 --color 1,1,1 \
      --stats -o "$dir/probe.json"
    (($(stat hits) > 0)) || fail "probe: the stroke on the floor of side hit nothing"
    (($(painted "$dir/probe.json") > $(painted "$dir/box.json"))) || fail "probe: no pixel painted"
    all_near "$dir/probe.json" "$green" 1e-5
    ok "$ibr_info" -s "$scene" -i "$dir/box.json"
    grep -q '^state: 1 layer' "$scratch/stdout" || { show "$scratch" >&2; fail "ibr-info -i: no state"; }
    ok "$ibr_info" -s "$scene" -i "$dir/box.json" --json
    ;;

  erase_restores)
    paint -i "$views" --box "$box" --color "$green" -o "$dir/box.json"
    paint -i "$dir/box.json" --erase-paint --box "$box" -o "$dir/erased.json"
    no_paint "$dir/erased.json"
    same "$dir/erased.json" "$views" "--erase-paint of the painted box"
    render -i "$dir/erased.json" -o "$dir/main.png"
    same "$dir/main.png" paint/main.png "the render from main after --erase-paint"
    render -i "$dir/erased.json" --view side -o "$dir/side.png"
    same "$dir/side.png" paint/side.png "the render from side after --erase-paint"
    paint -i "$dir/box.json" --erase-paint --mask paint/box.png -o "$dir/erased_mask.json"
    same "$dir/erased_mask.json" "$views" "--erase-paint --mask of the box's selection"
    # Erasing from side: the box as side sees it (it is all there).
    # (One painted pixel of ref1 may stay: it lands at a depth edge of the side view, where the
    # classification slope no longer spans the jump across a silhouette.)
    paint -i "$dir/box.json" --view side --erase-paint --box 50,40,115,95 -o "$dir/erased_side.json"
    n=$(painted "$dir/erased_side.json")
    ((n <= 1)) || fail "erased_side.json: $n painted pixels left, expected at most 1"
    # A smaller box: less paint, the rest as it was.
    paint -i "$dir/box.json" --erase-paint --box 60,55,80,80 -o "$dir/half.json"
    n=$(painted "$dir/half.json")
    ((n > 0 && n < $(painted "$dir/box.json"))) || fail "half.json: $n painted pixels, box.json $(painted "$dir/box.json")"
    paint_within "$dir/half.json" "$dir/box.json"
    all_near "$dir/half.json" "$green" 1e-6
    # Erasing where nothing is painted changes nothing.
    paint -i "$views" --erase-paint --box "$box" -o "$dir/nothing.json"
    same "$dir/nothing.json" "$views" "--erase-paint of an unpainted state"
    ;;

  eraser_ops)
    printf '%s\n' '[{"op": "stroke", "points": [[50, 62], [80, 58], [110, 66]], "brush": 7, "color": "#00ff00"},' \
      ' {"op": "erase", "points": [[50, 62], [80, 58], [110, 66]]}]' >"$dir/ops.json"
    paint -i "$views" --ops "$dir/ops.json" -o "$dir/erased.json"
    same "$dir/erased.json" "$views" "--ops stroke then erase"
    # The stroke alone paints (the erase takes the stroke's brush, 7).
    printf '%s\n' '[{"op": "stroke", "points": [[50, 62], [80, 58], [110, 66]], "brush": 7, "color": "#00ff00"}]' \
      >"$dir/stroke.json"
    paint -i "$views" --ops "$dir/stroke.json" -o "$dir/stroked.json"
    (($(painted "$dir/stroked.json") > 0)) || fail "--ops stroke painted nothing"
    all_near "$dir/stroked.json" 0,1,0 1e-6
    # On a painted state, with a command-line box first: the box stays, the stroke goes.
    paint -i "$views" --box "$box" --color "$green" -o "$dir/box.json"
    paint -i "$dir/box.json" --ops "$dir/ops.json" -o "$dir/box_erased.json"
    same "$dir/box_erased.json" "$dir/box.json" "--ops stroke then erase on a painted state"
    # In one command the eraser also takes back the box's paint under the stroke.
    paint -i "$views" --box "$box" --color "$green" --ops "$dir/ops.json" -o "$dir/box_and_ops.json"
    n=$(painted "$dir/box_and_ops.json")
    ((n > 0 && n < $(painted "$dir/box.json"))) ||
      fail "--box then --ops stroke and erase: $n painted pixels, the box $(painted "$dir/box.json")"
    paint_within "$dir/box_and_ops.json" "$dir/box.json"
    # A narrower eraser leaves the stroke's edges.
    printf '%s\n' '[{"op": "stroke", "points": [[50, 62], [80, 58], [110, 66]], "brush": 7, "color": "#00ff00"},' \
      ' {"op": "erase", "points": [[50, 62], [80, 58], [110, 66]], "brush": 3}]' >"$dir/narrow.json"
    paint -i "$views" --ops "$dir/narrow.json" -o "$dir/narrow_erased.json"
    n=$(painted "$dir/narrow_erased.json")
    ((n > 0 && n < $(painted "$dir/stroked.json"))) ||
      fail "a narrower eraser: $n painted pixels, the stroke $(painted "$dir/stroked.json")"
    paint_within "$dir/narrow_erased.json" "$dir/stroked.json"
    ;;

  ops_and_cmdline)
    paint -i "$views" --box "$box" --color "$green" -o "$dir/box.json"
    printf '[{"op": "box", "box": [%s], "color": "%s"}]\n' "$box" "$green" >"$dir/box_ops.json"
    paint -i "$views" --ops "$dir/box_ops.json" -o "$dir/ops.json"
    same "$dir/ops.json" "$dir/box.json" "--ops box vs --box"
    paint -i "$views" --mask paint/box.png --color "$green" -o "$dir/mask.json"
    same "$dir/mask.json" "$dir/box.json" "--mask of the box's selection vs --box"
    # --stencil, the old spelling of --mask: the same state, and one warning line.
    "$ibr_paint" -s "$scene" -i "$views" --stencil paint/box.png --color "$green" \
      -o "$dir/stencil.json" 2>"$scratch/stencil.err" || fail "ibr-paint --stencil failed"
    same "$dir/stencil.json" "$dir/box.json" "--stencil vs --box"
    [[ $(<"$scratch/stencil.err") == "ibr-paint: warning: --stencil is deprecated; use --mask" ]] ||
      fail "--stencil: stderr $(<"$scratch/stencil.err")"
    # Standard input and output.
    "$ibr_paint" -s "$scene" -i "$views" --ops - -o "$dir/ops_stdin.json" <"$dir/box_ops.json" ||
      fail "ibr-paint --ops - failed"
    same "$dir/ops_stdin.json" "$dir/box.json" "--ops - (standard input) vs --box"
    "$ibr_paint" -s "$scene" -i - --box "$box" --color "$green" -o - <"$views" >"$dir/pipe.json" ||
      fail "ibr-paint -i - -o - failed"
    same "$dir/pipe.json" "$dir/box.json" "-i - -o - vs files"
    # A stroke and a line, from the command line and from --ops (the brush and color current).
    paint -i "$views" --stroke "50,62;80,58;110,66" --line "60,90;100,95" --brush 4 --color "#3366cc" \
      -o "$dir/stroke.json"
    printf '%s\n' '[{"op": "stroke", "points": [[50, 62], [80, 58], [110, 66]], "brush": 4, "color": "#3366cc"},' \
      ' {"op": "line", "points": [[60, 90], [100, 95]]}]' >"$dir/stroke_ops.json"
    paint -i "$views" --ops "$dir/stroke_ops.json" -o "$dir/stroke_from_ops.json"
    same "$dir/stroke_from_ops.json" "$dir/stroke.json" "--ops stroke and line vs the command line"
    # The eyedropper: pick the box's color, paint a stroke on the floor with it.
    pick=0.2,0.4,0.6
    paint -i "$views" --box "$box" --color "$pick" -o "$dir/picked_box.json"
    before=$(painted "$dir/picked_box.json")
    paint -i "$dir/picked_box.json" --eyedrop 80,65 --stroke "10,105;40,110" --color "#ff0000" \
      -o "$dir/eyedrop.json"
    (($(painted "$dir/eyedrop.json") > before)) || fail "--eyedrop --stroke painted nothing"
    all_near "$dir/eyedrop.json" "$pick" 1e-5
    paint -i "$dir/picked_box.json" --stroke "10,105;40,110" --color "#ff0000" --eyedrop 80,65 \
      -o "$dir/eyedrop_last.json"
    same "$dir/eyedrop_last.json" "$dir/eyedrop.json" "--eyedrop after --stroke on the command line"
    printf '%s\n' '[{"op": "eyedrop", "at": [80, 65]}, {"op": "stroke", "points": [[10, 105], [40, 110]]}]' \
      >"$dir/eyedrop_ops.json"
    paint -i "$dir/picked_box.json" --ops "$dir/eyedrop_ops.json" -o "$dir/eyedrop_from_ops.json"
    same "$dir/eyedrop_from_ops.json" "$dir/eyedrop.json" "--ops eyedrop and stroke"
    # The ops file comes after the command line: a stroke in it paints over a command-line box.
    printf '%s\n' '[{"op": "box", "box": [60, 55, 100, 80], "color": "0,0,1"}]' >"$dir/blue_box.json"
    paint -i "$views" --box "$box" --color "$green" --ops "$dir/blue_box.json" -o "$dir/later.json"
    all_near "$dir/later.json" 0,0,1 1e-6
    # #rrggbb is sRGB: #cc0000 is linear 0.6038.
    paint -i "$views" --box "$box" --color "#cc0000" -o "$dir/srgb.json"
    all_near "$dir/srgb.json" 0.6038,0,0 1e-3
    ;;

  bucket)
    outline=(--outline --ellipse 80,65,18,10 --brush 3 --color "#0000ff")
    fill=(--bucket 80,65 --bucket-tolerance 0.3 --color "#ffff00")
    paint -i "$views" "${outline[@]}" -o "$dir/outline.json"
    paint -i "$dir/outline.json" "${fill[@]}" --save-canvas "$dir/filled.png" -o "$dir/filled.json"
    [[ $(png_info "$dir/filled.png") == "160 120 "* ]] || fail "--save-canvas: not a 160x120 PNG"
    paint -i "$views" --ellipse 80,65,22,14 -o "$dir/bound.json"
    n0=$(painted "$dir/outline.json") n1=$(painted "$dir/filled.json")
    ((n1 > n0 + 300)) || fail "the bucket inside the outline added $((n1 - n0)) painted pixels"
    paint_within "$dir/outline.json" "$dir/filled.json"
    paint_within "$dir/filled.json" "$dir/bound.json"
    # One ops list: the same containment.
    printf '%s\n' '[{"op": "ellipse", "ellipse": [80, 65, 18, 10], "outline": true, "brush": 3, "color": "#0000ff"},' \
      ' {"op": "bucket", "at": [80, 65], "tolerance": 0.3, "color": "#ffff00"}]' >"$dir/ops.json"
    paint -i "$views" --ops "$dir/ops.json" -o "$dir/ops_filled.json"
    (($(painted "$dir/ops_filled.json") > n0 + 300)) || fail "--ops: the bucket added no paint"
    paint_within "$dir/ops_filled.json" "$dir/bound.json"
    # The command line's outline then bucket, in one command: the same as the ops list.
    paint -i "$views" --outline --ellipse 80,65,18,10 --brush 3 --color "#0000ff" --bucket 80,65 \
      --bucket-tolerance 0.3 -o "$dir/cmdline_filled.json"
    paint_within "$dir/cmdline_filled.json" "$dir/bound.json"
    # Without the outline the same fill leaks over the wall and the floor.
    paint -i "$views" "${fill[@]}" -o "$dir/leak.json"
    (($(painted "$dir/leak.json") > 5 * $(painted "$dir/bound.json"))) ||
      fail "the bucket without an outline painted only $(painted "$dir/leak.json") pixels"
    ;;

  deterministic)
    args=(-i "$views" --stroke "50,62;80,58;110,66" --ellipse 80,90,15,8 --outline --brush 4
          --color "#3366cc" --bucket 80,90 --bucket-tolerance 0.3)
    paint "${args[@]}" --save-canvas "$dir/c1.png" -o "$dir/a1.json"
    paint "${args[@]}" --save-canvas "$dir/c2.png" -o "$dir/a2.json"
    same "$dir/a1.json" "$dir/a2.json" "ibr-paint twice"
    same "$dir/c1.png" "$dir/c2.png" "ibr-paint --save-canvas twice"
    LP_NUM_THREADS=1 paint "${args[@]}" --save-canvas "$dir/c3.png" -o "$dir/a3.json"
    same "$dir/a1.json" "$dir/a3.json" "ibr-paint with LP_NUM_THREADS=1"
    same "$dir/c1.png" "$dir/c3.png" "ibr-paint --save-canvas with LP_NUM_THREADS=1"
    largs=(-i "$dir/a1.json" --add --direction-from 80,60 --stroke "40,60;120,60" --stroke "60,40;60,90"
           --light-color 0.9,0.8,0.5 --brightness 0.7 --specular 2)
    relight "${largs[@]}" --save-normals "$dir/n1.exr" -o "$dir/l1.json"
    relight "${largs[@]}" --save-normals "$dir/n2.exr" -o "$dir/l2.json"
    same "$dir/l1.json" "$dir/l2.json" "ibr-relight twice"
    exr_mask_date "$dir/n1.exr" "$scratch/n1.exr"
    exr_mask_date "$dir/n2.exr" "$scratch/n2.exr"
    same "$scratch/n1.exr" "$scratch/n2.exr" "ibr-relight --save-normals twice"
    LP_NUM_THREADS=1 relight "${largs[@]}" --save-normals "$dir/n3.exr" -o "$dir/l3.json"
    same "$dir/l1.json" "$dir/l3.json" "ibr-relight with LP_NUM_THREADS=1"
    exr_mask_date "$dir/n3.exr" "$scratch/n3.exr"
    same "$scratch/n1.exr" "$scratch/n3.exr" "ibr-relight --save-normals with LP_NUM_THREADS=1"
    # -o - gives the file's bytes.
    ok "$ibr_paint" -s "$scene" "${args[@]}" -o -
    same "$scratch/stdout" "$dir/a1.json" "ibr-paint -o -"
    ;;

  inputs_unchanged)
    cp -- "$views" "$dir/in.json"
    printf '%s\n' '[{"op": "stroke", "points": [[50, 62], [110, 66]], "brush": 5}]' >"$dir/ops.json"
    cp -- paint/box.png "$dir/box.png"
    files=("$dir/in.json" "$dir/ops.json" "$dir/box.png" synth/teapot/*)
    md5sum -- "${files[@]}" >"$scratch/before"
    wait_next_second
    paint -i "$dir/in.json" --ops "$dir/ops.json" --box "$box" -o "$dir/p.json"
    paint -i "$dir/in.json" --mask "$dir/box.png" -o "$dir/p2.json"
    paint -i "$dir/p.json" --erase-paint --mask "$dir/box.png" -o "$dir/e.json"
    relight -i "$dir/in.json" --add --direction 0,1,0 --mask "$dir/box.png" -o "$dir/l.json"
    relight -i "$dir/in.json" --subtract --direction-from 80,60 --stroke "40,60;120,60" -o "$dir/l2.json"
    # Failures: nothing written, an existing output kept.
    cp -- "$dir/p.json" "$dir/keep.json"
    md5sum -- "$dir/keep.json" >"$scratch/keep"
    run_capture "$scratch" "$ibr_paint" -s "$scene" -i "$dir/in.json" --box "$box" --color blue -o "$dir/keep.json"
    expect_rc 2 "$scratch" "ibr-paint --color blue"
    run_capture "$scratch" "$ibr_relight" -s "$scene" -i "$dir/in.json" --add --view side \
      --direction-from 159,5 --box "$box" -o "$dir/keep.json"
    expect_rc 1 "$scratch" "ibr-relight --direction-from on a hole"
    run_capture "$scratch" "$ibr_paint" -s "$scene" -i "$dir/in.json" --ops paint/ops/bad_brush.json -o "$dir/keep.json"
    expect_rc 1 "$scratch" "ibr-paint --ops bad_brush.json"
    md5sum -c --quiet "$scratch/keep" >&2 || fail "a failed run changed its existing output"
    md5sum -c --quiet "$scratch/before" >&2 || fail "an input changed"
    # (ibr-paint and ibr-relight write the state only: no temporary file is left either.)
    no_temp_files "$dir"
    # The output may name the input: it is replaced, and equals a separate output.
    cp -- "$views" "$dir/inplace.json"
    paint -i "$dir/inplace.json" --ops "$dir/ops.json" --box "$box" -o "$dir/inplace.json"
    same "$dir/inplace.json" "$dir/p.json" "ibr-paint -i X -o X"
    ;;

  stats)
    paint -i "$views" --box "$box" --color "$green" --stats -o "$dir/s.json"
    [[ $(wc -l <"$scratch/stderr") -eq 1 && $(head -c 1 "$scratch/stderr") == "{" ]] ||
      { show "$scratch" >&2; fail "ibr-paint --stats: not one JSON line"; }
    for key in selected_pixels pixels_tested hits triangles_drawn; do stat "$key" >/dev/null; done
    grep -q '"ms":{' "$scratch/stderr" || fail "ibr-paint --stats: no \"ms\""
    (($(stat hits) > 0 && $(stat triangles_drawn) > 0)) || fail "ibr-paint --stats: $(<"$scratch/stderr")"
    [[ $(stat selected_pixels) -eq 1000 ]] || fail "ibr-paint --stats: selected_pixels $(stat selected_pixels)"
    (($(stat pixels_tested) > 0 && $(stat pixels_tested) <= 2 * npix)) ||
      fail "ibr-paint --stats: pixels_tested $(stat pixels_tested) > the $((2 * npix)) pixels"
    paint -i "$views" --box "$box" --color "$green" -o "$dir/plain.json"
    same "$dir/s.json" "$dir/plain.json" "ibr-paint with and without --stats"
    relight -i "$views" --add --direction 0,1,0 --stroke "40,60;120,60" --stats -o "$dir/l.json"
    [[ $(wc -l <"$scratch/stderr") -eq 1 && $(head -c 1 "$scratch/stderr") == "{" ]] ||
      { show "$scratch" >&2; fail "ibr-relight --stats: not one JSON line"; }
    for key in touched_pixels hits triangles_drawn; do stat "$key" >/dev/null; done
    grep -q '"ms":{' "$scratch/stderr" || fail "ibr-relight --stats: no \"ms\""
    (($(stat hits) > 0 && $(stat touched_pixels) > 0)) || fail "ibr-relight --stats: $(<"$scratch/stderr")"
    [[ $(painted "$dir/l.json") -eq $(stat hits) ]] ||
      fail "ibr-relight: $(painted "$dir/l.json") painted pixels, $(stat hits) hits"
    relight -i "$views" --add --direction 0,1,0 --stroke "40,60;120,60" -o "$dir/l_plain.json"
    same "$dir/l.json" "$dir/l_plain.json" "ibr-relight with and without --stats"
    ;;

  whole)
    # --whole paints the whole objects the box hits, in its one color: more pixels than the
    # box alone; --erase-paint --whole with the same box takes most of that paint back (it
    # grows over the painted colors, which differ from those the paint grew over).
    paint -i "$views" --box "$box" --color "$green" --stats -o "$dir/box.json"
    plain=$(painted "$dir/box.json")
    paint -i "$views" --box "$box" --color "$green" --whole --stats -o "$dir/whole.json"
    whole=$(painted "$dir/whole.json")
    ((whole > plain)) || fail "--whole painted $whole pixels, the box alone $plain"
    [[ $(painted "$dir/whole.json") -eq $(stat hits) ]] ||
      fail "--whole: $(painted "$dir/whole.json") painted pixels, $(stat hits) hits"
    paint -i "$dir/whole.json" --erase-paint --box "$box" -o "$dir/erased-box.json"
    paint -i "$dir/whole.json" --erase-paint --box "$box" --whole -o "$dir/erased.json"
    left=$(painted "$dir/erased.json")
    ((left < $(painted "$dir/erased-box.json") && 10 * left <= whole)) ||
      fail "--erase-paint --whole left $left of $whole painted pixels (the box alone $(painted "$dir/erased-box.json"))"
    ;;

  relight_add_subtract)
    light=(--direction-from 80,60 --stroke "40,60;120,60" --light-color 0.9,0.8,0.5 --specular 2)
    relight -i "$views" --add "${light[@]}" --brightness 0 -o "$dir/zero.json"
    render -i "$dir/zero.json" -o "$dir/zero.png"
    same "$dir/zero.png" paint/main.png "the render after a light of brightness 0"
    relight -i "$views" --add "${light[@]}" --brightness 0.7 -o "$dir/add.json"
    render -i "$dir/add.json" -o "$dir/add.png"
    differ "$dir/add.png" paint/main.png "the render after --add"
    render -i "$dir/add.json" --view side -o "$dir/add_side.png"
    differ "$dir/add_side.png" paint/side.png "the render from side after --add"
    relight -i "$dir/add.json" --subtract "${light[@]}" --brightness 0.7 -o "$dir/back.json"
    # The states differ by float rounding only (each color within 1e-5 of the reference color).
    changed "$dir/zero.json" "$dir/back.json" add 0,0,0 1e-5
    differ "$dir/back.json" "$dir/add.json" "--subtract after --add"
    # The 8-bit renders of add-then-subtract are the unpainted ones.
    render -i "$dir/back.json" -o "$dir/back.png"
    same "$dir/back.png" paint/main.png "the render after --add then --subtract"
    render -i "$dir/back.json" --view side -o "$dir/back_side.png"
    same "$dir/back_side.png" paint/side.png "the render from side after --add then --subtract"
    ;;

  relight_formula)
    # The floor's normal is +y; w = 0.5, l = 0.2,0.3,0.4: w l = 0.1,0.15,0.2. With e = 0,
    # (n.d)^e is 1 wherever n.d > 0, whatever the small errors of the z-buffer normals.
    light=(--box "$floor" --light-color 0.2,0.3,0.4 --brightness 0.5)
    relight -i "$views" --add --direction 0,1,0 --box "$floor" --brightness 0 -o "$dir/zero.json"
    relight -i "$views" --add --direction 0,1,0 --specular 0 "${light[@]}" -o "$dir/up.json"
    changed "$dir/zero.json" "$dir/up.json" add 0.1,0.15,0.2 1e-5
    relight -i "$views" --subtract --direction 0,1,0 --specular 0 "${light[@]}" -o "$dir/minus.json"
    changed "$dir/zero.json" "$dir/minus.json" add -0.1,-0.15,-0.2 1e-5
    # n.d < 0: no light (the pixels are painted with their own colors).
    relight -i "$views" --add --direction 0,-1,0 "${light[@]}" -o "$dir/down.json"
    same "$dir/down.json" "$dir/zero.json" "a light from below the floor"
    relight -i "$views" --add --direction 0,-1,0 --specular 0 "${light[@]}" -o "$dir/down0.json"
    same "$dir/down0.json" "$dir/zero.json" "a light from below the floor, e = 0"
    # d at 60 degrees from the normal (--direction is normalized): (n.d)^1 about 0.5 on (almost)
    # every pixel, and e = 2 gives the square of e = 1's factor on every pixel.
    relight -i "$views" --add --direction 0,1,1.7320508 --specular 1 "${light[@]}" -o "$dir/tilt1.json"
    relight -i "$views" --add --direction 0,1,1.7320508 --specular 2 "${light[@]}" -o "$dir/tilt2.json"
    changed "$dir/zero.json" "$dir/tilt1.json" ratio 0.1,0.15,0.2 1e-4  # the same factor per channel
    light_factors "$dir/zero.json" "$dir/tilt1.json" 0.1 >"$scratch/f1"
    light_factors "$dir/zero.json" "$dir/tilt2.json" 0.1 >"$scratch/f2"
    awk '{ n++; if ($1 > 0.499 && $1 < 0.501) k++ } END { exit !(n > 500 && k >= 0.9 * n) }' "$scratch/f1" ||
      fail "d at 60 degrees: (n.d) is not 0.5 on 90% of the floor pixels"
    paste -d ' ' "$scratch/f1" "$scratch/f2" |
      awk '{ d = $2 - $1 * $1; if (d < 0) d = -d; if (d > 1e-4) { print NR ": " $0; exit 1 } }' >&2 ||
      fail "e = 2: the factor is not the square of e = 1's"
    # A black light is diffuse: c + w c.
    relight -i "$views" --add --direction 0,1,0 --specular 0 --box "$floor" --light-color "#000000" \
      --brightness 0.5 -o "$dir/diffuse.json"
    changed "$dir/zero.json" "$dir/diffuse.json" scale 0.5,0.5,0.5 1e-5
    # Strokes compound; a stroke lights each pixel it touches once, even over itself.
    st="5,110;25,110"
    stroke=(--add --direction 0,1,0 --specular 0 --brush 5)
    relight -i "$views" "${stroke[@]}" --stroke "$st" --brightness 0 -o "$dir/stroke_zero.json"
    relight -i "$views" "${stroke[@]}" --stroke "$st" --light-color 0.2,0.3,0.4 --brightness 0.5 \
      -o "$dir/once.json"
    changed "$dir/stroke_zero.json" "$dir/once.json" add 0.1,0.15,0.2 1e-5
    relight -i "$views" "${stroke[@]}" --stroke "$st" --stroke "$st" --light-color 0.2,0.3,0.4 \
      --brightness 0.5 -o "$dir/twice.json"
    changed "$dir/stroke_zero.json" "$dir/twice.json" add 0.2,0.3,0.4 1e-5
    relight -i "$views" "${stroke[@]}" --stroke "5,110;25,110;5,110" --light-color 0.2,0.3,0.4 \
      --brightness 0.5 -o "$dir/back_and_forth.json"
    same "$dir/back_and_forth.json" "$dir/once.json" "a stroke over itself"
    # Light is added to a pixel's own color: its paint where painted.
    paint -i "$views" --box "$floor" --color 0.1,0.1,0.1 -o "$dir/gray.json"
    relight -i "$dir/gray.json" --add --direction 0,1,0 --specular 0 "${light[@]}" -o "$dir/gray_lit.json"
    [[ $(paint_masks "$dir/gray_lit.json") == "$(paint_masks "$dir/gray.json")" ]] ||
      fail "relighting painted pixels painted others"
    all_near "$dir/gray_lit.json" 0.2,0.25,0.3 1e-5
    ;;

  relight_save_normals)
    relight -i "$views" --add --direction 0,1,0 --box "$floor" --save-normals "$dir/main.exr" \
      -o "$dir/main.json"
    [[ -s $dir/main.json ]] || fail "--save-normals: no state written"
    relight -i "$views" --add --direction 0,1,0 --box "$floor" -o "$dir/plain.json"
    same "$dir/main.json" "$dir/plain.json" "ibr-relight with and without --save-normals"
    relight -i "$views" --view small --add --direction 0,1,0 --stroke 40,30 \
      --save-normals "$dir/small.exr" -o "$dir/small.json"
    for v in main small; do
      [[ $(head -c 4 "$dir/$v.exr" | od -An -tx1 | tr -d ' \n') == 762f3101 ]] || fail "$v.exr is not an OpenEXR file"
      [[ $(exr_channels "$dir/$v.exr" | sort | tr '\n' ' ') == "B G R " ]] ||
        fail "$v.exr: channels $(exr_channels "$dir/$v.exr" | tr '\n' ' '), expected R G B"
    done
    [[ $(exr_size "$dir/main.exr") == "160 120" ]] || fail "main.exr is $(exr_size "$dir/main.exr"), not 160 120"
    [[ $(exr_size "$dir/small.exr") == "80 60" ]] || fail "small.exr is $(exr_size "$dir/small.exr"), not 80 60"
    ;;

  *) fail "unknown case $case" ;;
esac
no_temp_files "$dir"
echo "ok: check-paint $case"
