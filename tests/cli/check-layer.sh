#!/usr/bin/env bash
# check-layer.sh IBR_LAYER IBR_RENDER CASE   (run in the fixture folder, after
# make-synth-fixtures.sh and make-edit-fixtures.sh; the scene is synth/dining, 2 components of
# 160x120; edit/paste.json holds layer0 and "plates" (active, cut from layer0 and pasted
# unmoved), edit/cut.json the same before the paste)
#
# ibr-layer cases (ctest cli.layer.CASE):
#   list          list prints the layers, their sublayers' on-pixel counts and the clipboard
#                 (plates + layer0 = every pixel, plates = the clipboard); the initial state
#                 has one all-on layer and an empty clipboard; -i - reads stdin
#   activate      activate 0 changes only "active_layer"; activate plates changes it back;
#                 -i - -o - gives the bytes of files
#   rename        rename plates dishes changes only the name; a layer renamed to its own
#                 name keeps the bytes
#   delete        delete 1 (the pasted layer) of edit/paste.json gives edit/cut.json's
#                 bytes; delete layer0 leaves "plates", active, the clipboard as it was
#   combine       combine 0 1 leaves one layer "layer0" with both sublayers (layer0's, then
#                 plates'), active; combine plates layer0 one "plates" (plates' first); the
#                 clipboard, views and render settings as they were; both render
#                 byte-identical to the initial state (edit/initial.png, which edit/paste.json
#                 renders like)
#   move          move --translate 0.3,0,0 changes only the active layer's world_from_object
#                 (translation 0.3 along x: the main camera's x axis is the world's), not
#                 layer0's or the clipboard's; the render changes; the inverse move gives the
#                 bytes of edit/paste.json back
#   rotate        move --rotate y,30 about the eye, the centroid (default) and a world point:
#                 the same rotation part, three different translations, layer0 unmoved, the
#                 render changes; --rotate y,0 keeps the bytes
#   scale         scale 2 --pivot eye: diagonal 2, translation -eye (--about eye, the old
#                 spelling, the same, with one warning); --pivot centroid another translation,
#                 and the default; --pivot 0,0,0 no translation; layer0 unmoved; scale 1 keeps
#                 the bytes
#   anywhere      -i, -o after the subcommand (move, rename) give the bytes of before it
#   list_json     list --json is JSON (python3): the layers, active layer and view, clipboard
#   show_only     show-only on sets "show_only_active": true and renders like the state
#                 without layer0 (not like the full state); show-only off gives the bytes back
#   dim           dim on sets "dim_inactive": true (nothing else) and changes the render (layer0
#                 is inactive); dim off gives the bytes back
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 3 ]] || { echo "usage: check-layer.sh IBR_LAYER IBR_RENDER CASE" >&2; exit 2; }
ibr_layer=$1
ibr_render=$2
case=$3
scene=synth/dining/scene.json
paste=edit/paste.json
initial=edit/initial.png  # the render of the initial state and of edit/paste.json
dir=out/layer-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

# tool NAME ARGS...: runs NAME (layer | render) -s SCENE ARGS...; exit 0, nothing on stderr
# and, unless ARGS hold "-o -" or the list subcommand, nothing on stdout (kept in
# $scratch/stdout).
tool() {
  local name=$1 bin=$ibr_layer
  shift
  [[ $name == render ]] && bin=$ibr_render
  run_capture "$scratch" "$bin" -s "$scene" "$@"
  expect_rc 0 "$scratch" "ibr-$name $*"
  if [[ " $* " != *" -o - "* && " $* " != *" list "* && -s $scratch/stdout ]]; then
    show "$scratch" >&2
    fail "ibr-$name $*: printed on stdout"
  fi
  [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "ibr-$name $*: printed on stderr"; }
}
layer() { tool layer "$@"; }
render() { tool render "$@"; }
same() {  # FILE FILE WHAT: byte-identical
  cmp -- "$1" "$2" >&2 || fail "$3: $1 and $2 differ"
}
differ() {  # FILE FILE WHAT
  if cmp -s -- "$1" "$2"; then fail "$3: $1 and $2 are the same"; fi
}
# unchanged A B KEY...: the top-level members KEY... of states A and B are the same.
unchanged() {
  local from=$1 to=$2 k
  shift 2
  for k in "$@"; do
    [[ $(state_section "$from" "$k") == "$(state_section "$to" "$k")" ]] || fail "$to: $k differs from $from's"
  done
}
layers_are() {  # FILE "NAME SUBLAYERS, ..." (as state_layers prints them, ", "-joined)
  local got
  got=$(state_layers "$1" | sed ':a;N;$!ba;s/\n/, /g')
  [[ $got == "$2" ]] || fail "$1: layers \"$got\", expected \"$2\""
}
active_is() {  # FILE N
  [[ $(state_top "$1" active_layer) == "$2" ]] || fail "$1: active_layer $(state_top "$1" active_layer), expected $2"
}
# wfo FILE N: layer N's (one sublayer) world_from_object, compact.
wfo() {
  local m
  m=$(state_wfo "$1" | sed -n "$(($2 + 1))p")
  [[ -n $m ]] || fail "$1: no world_from_object for layer $2"
  echo "$m"
}
# rotation_part MATRIX: the upper-left 3x3 of a compact 4x4 matrix.
rotation_part() {
  sed -E 's/\[([^],[]*),([^],[]*),([^],[]*),([^],[]*)\]/[\1,\2,\3]/g' <<<"$1"
}
# translation MATRIX: the last column of the first three rows, "x y z".
translation() {
  sed -E 's/^\[\[[^],]*,[^],]*,[^],]*,([^],]*)\],\[[^],]*,[^],]*,[^],]*,([^],]*)\],\[[^],]*,[^],]*,[^],]*,([^],]*)\].*/\1 \2 \3/' <<<"$1"
}

case $case in
  list)
    layer -i "$paste" list
    mapfile -t lines <"$scratch/stdout"
    [[ ${#lines[@]} -eq 7 ]] || { show "$scratch" >&2; fail "list: ${#lines[@]} lines, expected 7"; }
    [[ ${lines[0]} == 'state: 2 layers, active 1; view "main" of 1' ]] || fail "list: first line: ${lines[0]}"
    [[ ${lines[1]} == "  0 layer0" && ${lines[3]} == "  1 plates" ]] ||
      fail "list: layer lines \"${lines[1]}\", \"${lines[3]}\""
    [[ ${lines[5]} == "  clipboard (from layer 0):" ]] || fail "list: clipboard line: ${lines[5]}"
    re='^    sublayer 0: ref0 ([0-9]+) ref1 ([0-9]+)$'
    for k in 2 4 6; do
      [[ ${lines[k]} =~ $re ]] || fail "list: not a sublayer line: ${lines[k]}"
    done
    [[ ${lines[2]} =~ $re ]] && l0=("${BASH_REMATCH[1]}" "${BASH_REMATCH[2]}")
    [[ ${lines[4]} =~ $re ]] && pl=("${BASH_REMATCH[1]}" "${BASH_REMATCH[2]}")
    ((l0[0] + pl[0] == 19200 && l0[1] + pl[1] == 19200)) ||
      fail "list: layer0 (${l0[*]}) and plates (${pl[*]}) do not add up to 160x120 per component"
    ((pl[0] > 1000 && pl[1] > 1000)) || fail "list: plates has only ${pl[*]} pixels on"
    [[ ${lines[6]} == "${lines[4]}" ]] || fail "list: the clipboard (${lines[6]}) is not plates' (${lines[4]})"
    cp -- "$scratch/stdout" "$dir/paste.txt"
    "$ibr_layer" -s "$scene" -i - list <"$paste" >"$dir/stdin.txt" 2>"$scratch/stderr" ||
      fail "ibr-layer -i - list <$paste failed: $(<"$scratch/stderr")"
    [[ ! -s $scratch/stderr ]] || fail "ibr-layer -i - list: printed on stderr: $(<"$scratch/stderr")"
    same "$dir/stdin.txt" "$dir/paste.txt" "list -i - vs -i FILE"
    layer list
    [[ $(<"$scratch/stdout") == $'state: 1 layer, active 0; view "main" of 1\n  0 layer0\n    sublayer 0: ref0 19200 ref1 19200\n  clipboard: empty' ]] ||
      { show "$scratch" >&2; fail "list of the initial state"; }
    ;;
  activate)
    layer -i "$paste" -o "$dir/a0.json" activate 0
    active_is "$dir/a0.json" 0
    [[ $(<"$dir/a0.json") == "$(sed 's/^  "active_layer": 1,$/  "active_layer": 0,/' "$paste")" ]] ||
      fail "activate 0 changed more than active_layer"
    layer -i "$dir/a0.json" -o "$dir/a1.json" activate plates
    same "$dir/a1.json" "$paste" "activate 0, activate plates"
    "$ibr_layer" -s "$scene" -i - -o - activate 0 <"$paste" >"$dir/pipe.json" 2>"$scratch/stderr" ||
      fail "ibr-layer -i - -o - activate 0 failed: $(<"$scratch/stderr")"
    [[ ! -s $scratch/stderr ]] || fail "ibr-layer -i - -o -: printed on stderr: $(<"$scratch/stderr")"
    same "$dir/pipe.json" "$dir/a0.json" "-i - -o - vs files"
    no_temp_files "$dir"
    ;;
  rename)
    layer -i "$paste" -o "$dir/r.json" rename plates dishes
    [[ $(state_layers "$dir/r.json" | cut -d ' ' -f 1 | tr '\n' ' ') == "layer0 dishes " ]] ||
      fail "rename: layers $(state_layers "$dir/r.json" | tr '\n' ' ')"
    [[ $(<"$dir/r.json") == "$(sed 's/^      "name": "plates",$/      "name": "dishes",/' "$paste")" ]] ||
      fail "rename changed more than the name"
    layer -i "$paste" -o "$dir/own.json" rename plates plates
    same "$dir/own.json" "$paste" "rename to its own name"
    ;;
  delete)
    layer -i "$paste" -o "$dir/d1.json" delete 1
    same "$dir/d1.json" edit/cut.json "delete the pasted layer vs the state before the paste"
    layer -i "$paste" -o "$dir/d0.json" delete layer0
    layers_are "$dir/d0.json" "plates 1"
    active_is "$dir/d0.json" 0
    unchanged "$paste" "$dir/d0.json" clipboard views render components scenes
    [[ $(state_compact "$dir/d0.json" layers) == "$(state_compact "$paste" layers | sed 's/^"layers":\[{"name":"layer0".*},{"name":"plates"/"layers":[{"name":"plates"/')" ]] ||
      fail "delete layer0: plates changed"
    ;;
  combine)
    layer -i "$paste" -o "$dir/c.json" combine 0 1
    layers_are "$dir/c.json" "layer0 2"
    active_is "$dir/c.json" 0
    unchanged "$paste" "$dir/c.json" clipboard views render components scenes
    # layer0's sublayer, then plates': the layers section without the seam between them.
    [[ $(state_compact "$dir/c.json" layers) == "$(state_compact "$paste" layers | sed 's/]}]},{"name":"plates","sublayers":\[/]},/')" ]] ||
      fail "combine 0 1: the sublayers are not layer0's then plates'"
    layer -i "$paste" -o "$dir/c2.json" combine plates layer0
    layers_are "$dir/c2.json" "plates 2"
    active_is "$dir/c2.json" 0
    unchanged "$paste" "$dir/c2.json" clipboard views render
    [[ $(state_wfo "$dir/c2.json" | sort -u) == "$state_identity" ]] || fail "combine: a transform changed"
    render -i "$paste" -o "$dir/paste.png"
    same "$dir/paste.png" "$initial" "render of edit/paste.json (uncombined) vs the initial state"
    render -i "$dir/c.json" -o "$dir/c.png"
    same "$dir/c.png" "$initial" "render of combine 0 1 vs the initial state"
    render -i "$dir/c2.json" -o "$dir/c2.png"
    same "$dir/c2.png" "$initial" "render of combine plates layer0 vs the initial state"
    ;;
  move)
    layer -i "$paste" -o "$dir/m.json" move --translate 0.3,0,0
    [[ $(wfo "$dir/m.json" 0) == "$state_identity" ]] || fail "move: layer0 moved: $(wfo "$dir/m.json" 0)"
    m=$(wfo "$dir/m.json" 1)
    [[ $(rotation_part "$m") == "$(rotation_part "$state_identity")" ]] || fail "move --translate rotated plates: $m"
    [[ $(translation "$m") =~ ^(0\.3|0\.2999999*[0-9]*|0\.3000000*[0-9]*)\ -?0\.0\ -?0\.0$ ]] ||
      fail "move --translate 0.3,0,0: plates' translation is $(translation "$m"), expected 0.3 0 0 (main's x axis is the world's)"
    [[ $(state_wfo "$dir/m.json" clipboard) == "$state_identity" ]] || fail "move: the clipboard moved"
    unchanged "$paste" "$dir/m.json" clipboard views render components scenes
    [[ $(state_compact "$dir/m.json" layers | sed 's/"world_from_object":[^}]*}/W}/g') == \
      "$(state_compact "$paste" layers | sed 's/"world_from_object":[^}]*}/W}/g')" ]] ||
      fail "move: more than a transform changed in the layers"
    render -i "$dir/m.json" -o "$dir/m.png"
    differ "$dir/m.png" "$initial" "render after move --translate"
    layer -i "$dir/m.json" -o "$dir/back.json" move --translate -0.3,0,0
    same "$dir/back.json" "$paste" "move --translate 0.3,0,0 then -0.3,0,0"
    ;;
  rotate)
    layer -i "$paste" -o "$dir/eye.json" move --rotate y,30 --pivot eye
    layer -i "$paste" -o "$dir/centroid.json" move --rotate y,30
    layer -i "$paste" -o "$dir/point.json" move --rotate y,30 --pivot 0,0.7,0
    for f in eye centroid point; do
      [[ $(wfo "$dir/$f.json" 0) == "$state_identity" ]] || fail "move --rotate ($f): layer0 moved"
      m=$(wfo "$dir/$f.json" 1)
      [[ $m != "$state_identity" ]] || fail "move --rotate y,30 ($f): plates did not move"
      [[ $(rotation_part "$m") == "$(rotation_part "$(wfo "$dir/eye.json" 1)")" ]] ||
        fail "move --rotate y,30: the rotation about the $f differs from the one about the eye"
      [[ $(rotation_part "$m") =~ ^\[\[0\.866025403784438[0-9]*, ]] || fail "move --rotate y,30 ($f): R00 is not cos 30: $m"
      unchanged "$paste" "$dir/$f.json" clipboard views render
    done
    [[ $(translation "$(wfo "$dir/eye.json" 1)") != "$(translation "$(wfo "$dir/centroid.json" 1)")" &&
       $(translation "$(wfo "$dir/eye.json" 1)") != "$(translation "$(wfo "$dir/point.json" 1)")" &&
       $(translation "$(wfo "$dir/point.json" 1)") != "$(translation "$(wfo "$dir/centroid.json" 1)")" ]] ||
      fail "move --rotate: the eye, the centroid and 0,0.7,0 give the same translation"
    render -i "$dir/eye.json" -o "$dir/eye.png"
    differ "$dir/eye.png" "$initial" "render after move --rotate y,30 --pivot eye"
    layer -i "$paste" -o "$dir/zero.json" move --rotate y,0
    same "$dir/zero.json" "$paste" "move --rotate y,0"
    ;;
  scale)
    layer -i "$paste" -o "$dir/s.json" scale 2 --pivot eye
    # --about, the old spelling of --pivot: the same state, and one warning line.
    run_capture "$scratch" "$ibr_layer" -s "$scene" -i "$paste" -o "$dir/about.json" scale 2 --about eye
    expect_rc 0 "$scratch" "scale 2 --about eye"
    [[ $(<"$scratch/stderr") == "ibr-layer: warning: --about is deprecated; use --pivot" ]] ||
      fail "scale --about: stderr $(<"$scratch/stderr")"
    same "$dir/about.json" "$dir/s.json" "scale 2 --pivot eye vs scale 2 --about eye"
    [[ $(wfo "$dir/s.json" 0) == "$state_identity" ]] || fail "scale: layer0 moved"
    m=$(wfo "$dir/s.json" 1)
    [[ $(rotation_part "$m") == '[[2.0,0.0,0.0],[0.0,2.0,0.0],[0.0,0.0,2.0],[0.0,0.0,0.0]]' ]] ||
      fail "scale 2: plates' matrix is $m, expected diagonal 2"
    # About the eye (0, 1.75, 1.85): the translation is eye * (1 - 2).
    [[ $(translation "$m") =~ ^-?0\.0\ -1\.75\ -1\.8(5|49999*[0-9]*)$ ]] ||
      fail "scale 2 about the eye: translation $(translation "$m"), expected -eye"
    layer -i "$paste" -o "$dir/centroid.json" scale 2 --pivot centroid
    m2=$(wfo "$dir/centroid.json" 1)
    [[ $(rotation_part "$m2") == "$(rotation_part "$m")" && $(translation "$m2") != "$(translation "$m")" ]] ||
      fail "scale 2 --pivot centroid: $m2 (about the eye: $m)"
    # The default pivot is the centroid, as for move --rotate.
    layer -i "$paste" -o "$dir/default.json" scale 2
    same "$dir/default.json" "$dir/centroid.json" "scale 2 vs scale 2 --pivot centroid"
    layer -i "$paste" -o "$dir/point.json" scale 2 --pivot 0,0,0
    m3=$(wfo "$dir/point.json" 1)
    [[ $(translation "$m3") =~ ^-?0\.0\ -?0\.0\ -?0\.0$ ]] ||
      fail "scale 2 --pivot 0,0,0: translation $(translation "$m3"), expected 0"
    unchanged "$paste" "$dir/centroid.json" clipboard views render
    layer -i "$paste" -o "$dir/one.json" scale 1
    same "$dir/one.json" "$paste" "scale 1"
    ;;
  show_only)
    layer -i "$paste" -o "$dir/on.json" show-only on
    [[ $(<"$dir/on.json") == "$(sed 's/^    "show_only_active": false,$/    "show_only_active": true,/' "$paste")" ]] ||
      fail "show-only on: not \"show_only_active\": true (and nothing else changed)"
    render -i "$dir/on.json" -o "$dir/on.png"
    differ "$dir/on.png" "$initial" "show-only on vs the full render"
    layer -i "$paste" -o "$dir/plates.json" delete layer0
    render -i "$dir/plates.json" -o "$dir/plates.png"
    same "$dir/on.png" "$dir/plates.png" "show-only on (plates active) vs the state without layer0"
    layer -i "$dir/on.json" -o "$dir/off.json" show-only off
    same "$dir/off.json" "$paste" "show-only on, show-only off"
    ;;
  dim)
    layer -i "$paste" -o "$dir/on.json" dim on
    [[ $(<"$dir/on.json") == "$(sed 's/^    "dim_inactive": false,$/    "dim_inactive": true,/' "$paste")" ]] ||
      fail "dim on: not \"dim_inactive\": true (and nothing else changed)"
    render -i "$dir/on.json" -o "$dir/on.png"
    differ "$dir/on.png" "$initial" "dim on (layer0 inactive) vs the full render"
    layer -i "$dir/on.json" -o "$dir/off.json" dim off
    same "$dir/off.json" "$paste" "dim on, dim off"
    ;;
  anywhere)
    # The tool's own options after the subcommand give what they give before it.
    layer -i "$paste" -o "$dir/before.json" move --translate 0.5,0,0
    layer move --translate 0.5,0,0 -i "$paste" -o "$dir/after.json"
    same "$dir/after.json" "$dir/before.json" "options after move"
    layer -i "$paste" rename plates dishes -o "$dir/renamed.json"
    layer -i "$paste" -o "$dir/renamed_before.json" rename plates dishes
    same "$dir/renamed.json" "$dir/renamed_before.json" "-o after rename"
    ;;
  list_json)
    layer -i "$paste" list --json
    python3 -c '
import json, sys
d = json.load(sys.stdin)
assert [l["name"] for l in d["layers"]] == ["layer0", "plates"], d["layers"]
assert d["active_layer"] == 1 and d["active_view"] == "main", d
assert d["clipboard"] is not None and d["views"][0]["width"] == 160, d
' <"$scratch/stdout" || { show "$scratch" >&2; fail "list --json: not the expected JSON"; }
    layer list -i "$paste" --json
    python3 -c 'import json, sys; json.load(sys.stdin)' <"$scratch/stdout" || fail "list -i --json"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: $case"
