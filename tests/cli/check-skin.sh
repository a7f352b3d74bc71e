#!/usr/bin/env bash
# check-skin.sh IBR_SKIN IBR_RENDER CASE   (run in the fixture folder, after
# make-synth-fixtures.sh and make-edit-fixtures.sh; the scene is synth/dining, 2 components of
# 160x120, display view "main" 160x120; the states' default skin threshold is 0.98)
#
# ibr-skin cases (ctest cli.skin.CASE):
#   threshold  --threshold 0.98 (the default) keeps a state's bytes; --threshold 0.9 changes
#              only "skin_threshold" (to 0.9) and the triangle render (vs the initial
#              state's, which 0.98 renders like); --threshold 1 (keep every quad) is taken
#   scalpel    --scalpel "10,60;150,60" across the display removes a line's worth of pixels
#              from layer0 (masks no longer "all"; 1..999 pixels per component, counted
#              from the masks), leaves the clipboard null and changes the render; the
#              same cut twice gives the same bytes; with --threshold both apply
#   scalpel_layers  the scalpel takes from the active layer only (edit/paste.json: plates
#              loses pixels, layer0 keeps its masks) and leaves a clipboard as it was (the
#              pixels are discarded)
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 3 ]] || { echo "usage: check-skin.sh IBR_SKIN IBR_RENDER CASE" >&2; exit 2; }
ibr_skin=$1
ibr_render=$2
case=$3
scene=synth/dining/scene.json
line='10,60;150,60'
initial=edit/initial.png  # the render of the initial state
dir=out/skin-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

# tool NAME ARGS...: runs NAME (skin | render) -s SCENE ARGS...; exit 0, nothing printed.
tool() {
  local name=$1 bin=$ibr_skin
  shift
  [[ $name == render ]] && bin=$ibr_render
  run_capture "$scratch" "$bin" -s "$scene" "$@"
  expect_rc 0 "$scratch" "ibr-$name $*"
  [[ ! -s $scratch/stdout ]] || { show "$scratch" >&2; fail "ibr-$name $*: printed on stdout"; }
  [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "ibr-$name $*: printed on stderr"; }
}
skin() { tool skin "$@"; }
render() { tool render "$@"; }
same() {  # FILE FILE WHAT: byte-identical
  cmp -- "$1" "$2" >&2 || fail "$3: $1 and $2 differ"
}
differ() {  # FILE FILE WHAT
  if cmp -s -- "$1" "$2"; then fail "$3: $1 and $2 are the same"; fi
}
# on_pixels STATE N: $px = "REF0 REF1", the on-pixels of layer N's masks (one sublayer; not in
# a $(...): a failure there would not end the test).
on_pixels() {
  local -a m
  mapfile -t m < <(state_masks "$1" "$2")
  [[ ${#m[@]} -eq 2 && ${m[0]} == "ref0 "* && ${m[1]} == "ref1 "* ]] || fail "$1: layer $2 has not one sublayer of masks ref0, ref1"
  px="$(mask_count "${m[0]#ref0 }" 19200) $(mask_count "${m[1]#ref1 }" 19200)"
}
# removed BEFORE AFTER: fails unless each component lost 1..999 pixels ("REF0 REF1" pairs).
removed() {
  local -a b a
  read -r -a b <<<"$1"
  read -r -a a <<<"$2"
  ((a[0] < b[0] && a[1] < b[1] && b[0] - a[0] < 1000 && b[1] - a[1] < 1000)) ||
    fail "--scalpel $line: on-pixels $1 -> $2, expected a loss of 1..999 per component"
}

case $case in
  threshold)
    skin -i edit/copy.json --threshold 0.98 -o "$dir/t98.json"
    same "$dir/t98.json" edit/copy.json "--threshold 0.98 (the default)"
    skin -i edit/copy.json --threshold 0.9 -o "$dir/t90.json"
    [[ $(state_section "$dir/t90.json" render | grep -c '^    "skin_threshold": 0.9$') -eq 1 ]] ||
      fail "--threshold 0.9: $(state_section "$dir/t90.json" render | grep skin_threshold)"
    [[ $(<"$dir/t90.json") == "$(sed 's/^    "skin_threshold": 0.98$/    "skin_threshold": 0.9/' edit/copy.json)" ]] ||
      fail "--threshold 0.9 changed more than skin_threshold"
    skin --threshold 1 -o "$dir/t1.json"
    grep -q '^    "skin_threshold": 1\.0$' "$dir/t1.json" || fail "--threshold 1: $(grep skin_threshold "$dir/t1.json")"
    render -i "$dir/t98.json" -o "$dir/t98.png"
    same "$dir/t98.png" "$initial" "render at --threshold 0.98 vs the initial state"
    render -i "$dir/t90.json" -o "$dir/t90.png"
    differ "$dir/t90.png" "$initial" "render at --threshold 0.9 vs the default 0.98"
    ;;
  scalpel)
    skin --scalpel "$line" -o "$dir/k.json"
    [[ $(state_top "$dir/k.json" clipboard) == null ]] || fail "--scalpel: the clipboard is $(state_top "$dir/k.json" clipboard), not null"
    [[ $(state_layers "$dir/k.json") == "layer0 1" ]] || fail "--scalpel: layers $(state_layers "$dir/k.json" | tr '\n' ' ')"
    n=$(state_section "$dir/k.json" layers | grep -c '^ *"ref[01]": "rle:[^"]*",\?$')
    [[ $n -eq 2 ]] || fail "--scalpel: $n of layer0's 2 masks are \"rle:\" (no longer all on)"
    on_pixels "$dir/k.json" 0
    removed "19200 19200" "$px"
    render -i "$dir/k.json" -o "$dir/k.png"
    differ "$dir/k.png" "$initial" "render after --scalpel"
    skin --scalpel "$line" -o "$dir/k2.json"
    same "$dir/k2.json" "$dir/k.json" "the same --scalpel twice"
    skin --scalpel "$line" --threshold 0.9 -o "$dir/both.json"
    grep -q '^    "skin_threshold": 0.9$' "$dir/both.json" || fail "--scalpel --threshold 0.9: threshold not set"
    [[ $(state_top "$dir/both.json" clipboard) == null ]] || fail "--scalpel --threshold 0.9: the clipboard is not null"
    [[ $(state_section "$dir/both.json" layers | grep -c '^ *"ref[01]": "rle:') -eq 2 ]] ||
      fail "--scalpel --threshold 0.9: layer0's masks are not cut"
    no_temp_files "$dir"
    ;;
  scalpel_layers)
    skin -i edit/paste.json --scalpel "$line" -o "$dir/p.json"
    [[ $(state_layers "$dir/p.json" | tr '\n' ' ') == "layer0 1 plates 1 " ]] ||
      fail "--scalpel: layers $(state_layers "$dir/p.json" | tr '\n' ' ')"
    on_pixels edit/paste.json 0
    l0=$px
    on_pixels edit/paste.json 1
    l1=$px
    on_pixels "$dir/p.json" 0
    [[ $px == "$l0" ]] || fail "--scalpel with plates active: layer0 changed ($l0 -> $px)"
    on_pixels "$dir/p.json" 1
    removed "$l1" "$px"
    for k in clipboard views render components scenes; do
      [[ $(state_section "$dir/p.json" $k) == "$(state_section edit/paste.json $k)" ]] || fail "--scalpel: $k changed"
    done
    skin -i edit/cut.json --scalpel "$line" -o "$dir/c.json"
    [[ $(state_section "$dir/c.json" clipboard) == "$(state_section edit/cut.json clipboard)" ]] ||
      fail "--scalpel: the clipboard of edit/cut.json changed (the cut pixels are to be discarded)"
    on_pixels edit/cut.json 0
    l0=$px
    on_pixels "$dir/c.json" 0
    removed "$l0" "$px"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: $case"
