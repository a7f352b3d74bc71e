#!/usr/bin/env bash
# check-fill.sh IBR_SYNTH IBR_CUT IBR_FILL IBR_LAYER IBR_RENDER IBR_INFO IBR_EXPORT IBR_PAINT IBR_RELIGHT CASE
# ibr-fill (docs/design.md §6.11) on a dining room of 3 references of 160x120 whose teapot was
# cut from every reference (ibr-cut --whole, one polygon in the main view), in out/fill-CASE:
#   basic          a layer "fill" is appended (the active layer stays), the state is version 2,
#                  --stats counts add up (from_references + carried + inpainted + left =
#                  removed, nearly all filled), one info line unless -q; --no-inpaint fills
#                  only real pixels; ibr-info lists the filled pixels
#   deterministic  the same bytes at --threads 1 and 2
#   layer          deleting the fill layer renders the cut state byte for byte; the fill
#                  changes the render; paint on the active fill layer, then erased, gives back
#                  the fill's render byte for byte (the fill's colors are its own, not paint);
#                  light of brightness 0 on it commits the fill's colors, not the teapot's
#   twice          a second fill fills only what the first left (nothing: exit 1, nothing
#                  written); a layer name in use is refused; after a second cut, a second fill
#                  makes "fill-2"
#   export         the PLY of the filled state holds the filled points (more than the cut's);
#                  nerfstudio --mask-filled masks out what the fill drew
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 10 ]] || { echo "usage: check-fill.sh IBR_SYNTH IBR_CUT IBR_FILL IBR_LAYER IBR_RENDER IBR_INFO IBR_EXPORT IBR_PAINT IBR_RELIGHT CASE" >&2; exit 2; }
ibr_synth=$1 ibr_cut=$2 ibr_fill=$3 ibr_layer=$4 ibr_render=$5 ibr_info=$6 ibr_export=$7 ibr_paint=$8 ibr_relight=$9 case=${10}
dir=out/fill-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch
scene=$dir/dining/scene.json
# The teapot in the main view (ref0) of the front layout at 160x120.
teapot="86.5,54.5;101.5,49.5;104.5,49.75;122.5,56.25;115.75,64.5;109,68.75;106.5,69.5;101.5,69.75;94.25,67.5;87.5,58.5"
run_ok "ibr-synth" "$ibr_synth" dining -o "$dir/dining" --views 3 --size 160x120 -q
run_ok "ibr-cut --whole" "$ibr_cut" -s "$scene" --whole --polygon "$teapot" -o "$dir/cut.json"
fill_() { run_ok "ibr-fill $*" "$ibr_fill" -s "$scene" "$@"; }
stat() {
  local v
  v=$(json_int "$scratch/stderr" "$1")
  [[ -n $v ]] || { show "$scratch" >&2; fail "--stats: no \"$1\""; }
  echo "$v"
}

case $case in
  basic)
    fill_ -i "$dir/cut.json" -o "$dir/filled.json" --stats
    removed=$(stat removed) real=$(stat from_references) carried=$(stat carried)
    inpainted=$(stat inpainted) left=$(stat left)
    ((removed > 1000)) || fail "removed $removed: the teapot's pixels expected"
    ((real + carried + inpainted + left == removed)) ||
      fail "counts $real + $carried + $inpainted + $left != removed $removed"
    ((real > 0 && inpainted > 0 && left * 50 < removed)) ||
      fail "real $real, inpainted $inpainted, left $left of $removed"
    grep -q "^ibr-fill: $((removed - left)) of $removed removed pixels filled" "$scratch/stderr" ||
      { show "$scratch" >&2; fail "no info line"; }
    [[ $(state_top "$dir/filled.json" ibr_state) == 2 ]] || fail "a filled state is not version 2"
    [[ $(state_top "$dir/cut.json" ibr_state) == 1 ]] || fail "a state without fill is not version 1"
    [[ $(state_layers "$dir/filled.json" | cut -d' ' -f1 | tr '\n' ' ') == "layer0 fill " ]] ||
      fail "layers: $(state_layers "$dir/filled.json" | tr '\n' ' ')"
    [[ $(state_top "$dir/filled.json" active_layer) == 0 ]] || fail "the active layer changed"
    fill_ -i "$dir/cut.json" -o "$dir/quiet.json" -q
    [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "-q printed on stderr"; }
    cmp -s "$dir/quiet.json" "$dir/filled.json" || fail "-q changed the state"
    fill_ -i "$dir/cut.json" -o "$dir/real.json" --no-inpaint --stats
    (($(stat inpainted) == 0 && $(stat carried) == 0 && $(stat from_references) == real)) ||
      fail "--no-inpaint: $(cat "$scratch/stderr")"
    run_capture "$scratch" "$ibr_info" -s "$scene" -i "$dir/filled.json"
    expect_rc 0 "$scratch" "ibr-info"
    grep -q "filled: ref0 [1-9]" "$scratch/stdout" || { show "$scratch" >&2; fail "ibr-info does not list the filled pixels"; }
    ;;
  deterministic)
    fill_ -i "$dir/cut.json" -o "$dir/t1.json" --threads 1 -q
    fill_ -i "$dir/cut.json" -o "$dir/t2.json" --threads 2 -q
    cmp -- "$dir/t1.json" "$dir/t2.json" >&2 || fail "--threads 1 and 2 differ"
    ;;
  layer)
    fill_ -i "$dir/cut.json" -o "$dir/filled.json" -q
    run_ok "ibr-layer delete" "$ibr_layer" -s "$scene" -i "$dir/filled.json" -o "$dir/deleted.json" delete fill
    for s in cut filled deleted; do
      run_ok "ibr-render $s" "$ibr_render" -s "$scene" -i "$dir/$s.json" --from-ref ref1 -o "$dir/$s.png"
    done
    cmp -- "$dir/deleted.png" "$dir/cut.png" >&2 || fail "without the fill layer, not the cut's render"
    ! cmp -s -- "$dir/filled.png" "$dir/cut.png" || fail "the fill changed nothing in the render"
    # Paint over the filled teapot region on the active fill layer, then erase it.
    run_ok "ibr-layer activate" "$ibr_layer" -s "$scene" -i "$dir/filled.json" -o "$dir/active.json" activate 1
    run_ok "ibr-paint" "$ibr_paint" -s "$scene" -i "$dir/active.json" --polygon "$teapot" --color '#00ff00' -o "$dir/painted.json"
    run_ok "ibr-paint --erase-paint" "$ibr_paint" -s "$scene" -i "$dir/painted.json" --polygon "$teapot" --erase-paint -o "$dir/erased.json"
    run_ok "ibr-relight" "$ibr_relight" -s "$scene" -i "$dir/active.json" --polygon "$teapot" --add --brightness 0 --direction 0,0,-1 -o "$dir/relit.json"
    for s in active painted erased relit; do
      run_ok "ibr-render $s" "$ibr_render" -s "$scene" -i "$dir/$s.json" --from-ref ref1 -o "$dir/$s.png"
    done
    ! cmp -s -- "$dir/painted.png" "$dir/active.png" || fail "paint on the fill layer changed nothing"
    cmp -- "$dir/erased.png" "$dir/active.png" >&2 || fail "erased paint on the fill layer: not the fill's render"
    cmp -- "$dir/relit.png" "$dir/active.png" >&2 || fail "no light on the fill layer changed its render"
    ;;
  twice)
    fill_ -i "$dir/cut.json" -o "$dir/filled.json" --stats
    left=$(stat left)
    # A second fill fills only what the first left, if anything.
    run_capture "$scratch" "$ibr_fill" -s "$scene" -i "$dir/filled.json" -o "$dir/again.json" --stats
    if ((left == 0)); then
      expect_rc 1 "$scratch" "a second fill"
      grep -q '^ibr-fill: error: nothing to fill' "$scratch/stderr" || { show "$scratch" >&2; fail "no clear message"; }
      [[ ! -e $dir/again.json ]] || fail "a fill with nothing to fill wrote a state"
    else
      expect_rc 0 "$scratch" "a second fill"
      (($(stat removed) == left)) || fail "a second fill: removed $(stat removed), the first left $left"
    fi
    run_capture "$scratch" "$ibr_fill" -s "$scene" -i "$dir/cut.json" --name layer0 -o "$dir/never.json"
    expect_rc 1 "$scratch" "--name of a layer in use"
    [[ ! -e $dir/never.json ]] || fail "--name in use wrote a state"
    # A second removal (the vase, a box in the main view), filled again.
    run_ok "second cut" "$ibr_cut" -s "$scene" -i "$dir/filled.json" --whole --box 62,40,72,62 -o "$dir/cut2.json"
    fill_ -i "$dir/cut2.json" -o "$dir/filled2.json" -q
    [[ $(state_layers "$dir/filled2.json" | cut -d' ' -f1 | tr '\n' ' ') == "layer0 fill fill-2 " ]] ||
      fail "layers after a second fill: $(state_layers "$dir/filled2.json" | tr '\n' ' ')"
    ;;
  export)
    fill_ -i "$dir/cut.json" -o "$dir/filled.json" -q
    for s in cut filled; do
      run_ok "ibr-export ply $s" "$ibr_export" -s "$scene" -i "$dir/$s.json" --format ply -o "$dir/$s.ply" -q
    done
    vertices() { sed -n -E 's/^element vertex ([0-9]+)\r?$/\1/p' "$1" | head -n 1; }
    cut_points=$(vertices "$dir/cut.ply") filled_points=$(vertices "$dir/filled.ply")
    ((filled_points > cut_points + 1000)) || fail "PLY: $filled_points points filled, $cut_points cut"
    run_ok "ibr-export nerfstudio" "$ibr_export" -s "$scene" -i "$dir/filled.json" --format nerfstudio \
      -o "$dir/ns" --mask-filled -q
    run_ok "ibr-export nerfstudio" "$ibr_export" -s "$scene" -i "$dir/filled.json" --format nerfstudio \
      -o "$dir/ns-all" -q
    ! cmp -s -- "$dir/ns/masks/ref0.png" "$dir/ns-all/masks/ref0.png" ||
      fail "--mask-filled: the masks do not mark the filled pixels"
    cmp -- "$dir/ns/images/ref0.png" "$dir/ns-all/images/ref0.png" >&2 || fail "--mask-filled changed the colors"
    ;;
  *) fail "unknown case $case" ;;
esac
