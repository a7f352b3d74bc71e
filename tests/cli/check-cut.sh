#!/usr/bin/env bash
# check-cut.sh IBR_CUT IBR_PASTE IBR_RENDER CASE   (run in the fixture folder, after
# make-synth-fixtures.sh and make-edit-fixtures.sh; the scene is synth/dining, 2 components of
# 160x120, its display view "main" is ref0's camera, 160x120)
#
# ibr-cut cases (ctest cli.cut.CASE):
#   box               --box writes a state: clipboard set (source_layer 0), layer0's masks
#                     no longer all "all", and exactly the complement of the clipboard's
#                     (layer0 was all on); --view main is the default; nothing printed
#   copy              --copy leaves layer0's masks "all"; its clipboard is the cut's
#   more              --more adds to the clipboard: copy A, copy --more B = copy A+B (bytes);
#                     cut A, cut --more B keeps A's clipboard pixels and adds B's; without
#                     --more the clipboard is B's only, layer0 the same
#   stats             --stats: one JSON line on stderr (selected_pixels, pixels_tested, hits,
#                     triangles_drawn, the reference counters), the same state as without; hits = the clipboard's
#                     on-pixels; pixel centers decide selected_pixels; --allow-empty; a
#                     point-mode state is classified without triangles
#   selection_png     --save-selection writes a 160x120 8-bit gray PNG; --mask of it selects
#                     the same pixels (same state bytes as the box)
#   shapes            --ellipse and --polygon select about their area; their union selects
#                     at least as many pixels and hits as either; --scissors selects; box
#                     corners in any order, a repeated box, the same state
#   deterministic     the same cut twice gives the same bytes, -o - the same as a file,
#                     LP_NUM_THREADS=1 the same as the default
#   inputs_unchanged  the -i state, the scene's files and the --mask image keep their md5sums
#   keeps_output      failed cuts and pastes leave an existing state and selection PNG alone
#   render            ibr-render -i of the cut state differs from the initial state's render
#   whole             --whole takes at least the plain cut's pixels and more (whole_grown > 0
#                     in --stats), no more with --whole-limit 0, the same bytes at --threads 1
#                     and 2; --from-ref ref0 is the
#                     main view's camera (the same state as --view main); --ref-mask ref1=M
#                     alone takes pixels of ref1 and nothing of ref0 (of a reference the
#                     state disables: exit 1, nothing written); a --more through the
#                     hole a cut opened classifies against the removed pixels
# ibr-paste cases (ctest cli.paste.NAME runs CASE paste_NAME):
#   paste_layers      a new layer (default name layer1; --name), made active, with the
#                     clipboard's masks; layer0 and the clipboard as they were; pasting again
#                     (also in place, -i X -o X) gives layer2
#   paste_pipe        ibr-cut -o - | ibr-paste -i - equals the same through files; so does
#                     ibr-paste -o -
#   paste_render      cut + paste without a move renders byte-identical to the initial state
#                     (triangle and point modes)
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 4 ]] || { echo "usage: check-cut.sh IBR_CUT IBR_PASTE IBR_RENDER CASE" >&2; exit 2; }
ibr_cut=$1
ibr_paste=$2
ibr_render=$3
case=$4
scene=synth/dining/scene.json
box=40,40,100,90    # the box of the fixture's edit/cut.json: 60x50 = 3000 pixel centers
box2=100,20,150,60  # a second box, next to the first (2000 pixel centers)
npix=$((160 * 120))
dir=out/cut-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

# tool NAME ARGS...: runs NAME (cut | paste | render) -s SCENE ARGS...; exit 0 and nothing on
# stdout (ARGS without "-o -") or stderr (ARGS without --stats); stderr stays in
# $scratch/stderr.
tool() {
  local name=$1 bin
  shift
  case $name in
    cut) bin=$ibr_cut ;;
    paste) bin=$ibr_paste ;;
    render) bin=$ibr_render ;;
  esac
  run_capture "$scratch" "$bin" -s "$scene" "$@"
  expect_rc 0 "$scratch" "ibr-$name $*"
  if [[ " $* " != *" -o - "* && -s $scratch/stdout ]]; then
    show "$scratch" >&2
    fail "ibr-$name $*: printed on stdout"
  fi
  if [[ " $* " != *" --stats "* && -s $scratch/stderr ]]; then
    show "$scratch" >&2
    fail "ibr-$name $*: printed on stderr"
  fi
}
cut_() { tool cut "$@"; }
paste_() { tool paste "$@"; }
render() { tool render "$@"; }
# stat KEY: the counter KEY of the last --stats run.
stat() {
  local v
  v=$(json_int "$scratch/stderr" "$1")
  [[ -n $v ]] || { show "$scratch" >&2; fail "--stats: no \"$1\""; }
  echo "$v"
}
same() {  # FILE FILE WHAT: byte-identical
  cmp -- "$1" "$2" >&2 || fail "$3: $1 and $2 differ"
}

# --- reading states (sorted keys, 2-space indentation: top-level keys at 2 spaces, layers
# at 4, a layer's keys at 6) -------------------------------------------------------------
# section FILE KEY: the lines of the top-level member KEY.
section() {
  awk -v key="$2" '$0 ~ "^  \"" key "\": " { on = 1; print; next } on && /^  []"}]/ { on = 0 } on' "$1"
}
# masks FILE clipboard | masks FILE layers N: "NAME TEXT" for each mask of the clipboard (all
# its sublayers) or of layer N (all its sublayers), in file order.
masks() {
  section "$1" "$2" | awk -v want="${3:-}" '
    /^    \{/ { layer++ }
    want != "" && layer != want + 1 { next }
    /^ +"[^"]+": "(all|none|rle:[^"]*)",?$/ {
      line = $0; sub(/^ +"/, "", line); sub(/",?$/, "", line); sub(/": "/, " ", line); print line
    }'
}
# layer_names FILE: the layers' names, one a line.
layer_names() {
  section "$1" layers | sed -n -E 's/^      "name": "(.*)",?$/\1/p'
}
# top FILE KEY: the value of a top-level scalar member.
top() {
  sed -n -E "s/^  \"$2\": (.*[^,]),?\$/\\1/p" "$1"
}
# mask_runs TEXT: the run lengths of an "rle:" mask, one a line, alternating off and on,
# starting with off (docs/design.md §5.2: base64 of LEB128 varints).
mask_runs() {
  local enc=${1#rle:} v=0 sh=0 x
  while ((${#enc} % 4)); do enc+='='; done
  for x in $(printf '%s' "$enc" | base64 -d | od -An -v -tu1); do
    v=$((v | ((x & 127) << sh)))
    if ((x < 128)); then
      echo "$v"
      v=0 sh=0
    else
      sh=$((sh + 7))
    fi
  done
}
# mask_bits TEXT: the mask as a string of $npix "0"/"1" characters.
mask_bits() {
  local text=$1 r on=0 out='' pad
  case $text in
    all | none)
      printf -v pad '%*s' "$npix" ''
      [[ $text == all ]] && echo "${pad// /1}" || echo "${pad// /0}"
      return ;;
    rle:*) ;;
    *) fail "not a mask: $text" ;;
  esac
  for r in $(mask_runs "$text"); do
    printf -v pad '%*s' "$r" ''
    ((on)) && out+=${pad// /1} || out+=${pad// /0}
    on=$((1 - on))
  done
  [[ ${#out} -eq $npix ]] || fail "mask $text covers ${#out} pixels, not $npix"
  echo "$out"
}
# mask_ones TEXT: the number of on-pixels of the mask.
mask_ones() {
  local r on=0 n=0
  case $1 in
    all) echo "$npix"; return ;;
    none) echo 0; return ;;
  esac
  for r in $(mask_runs "$1"); do
    ((on)) && n=$((n + r))
    on=$((1 - on))
  done
  echo "$n"
}
# subset A B: every on-pixel of mask_bits A is on in B.
# (grep -c, not grep -q: under pipefail, grep -q quitting early fails paste with SIGPIPE.)
subset() {
  [[ $(paste -d ' ' <(fold -w 1 <<<"$1") <(fold -w 1 <<<"$2") | grep -cx '1 0') -eq 0 ]]
}
# mask_of FILE SECTION N NAME: the text of component NAME's mask (layers: of layer N).
mask_of() {
  local t
  t=$(masks "$1" "$2" "$3" | sed -n "s/^$4 //p")
  [[ -n $t && $t != *$'\n'* ]] || fail "$1: not one $2${3:+ $3} mask of $4: $t"
  echo "$t"
}
# complementary FILE: layer0's mask of each component is the complement of the clipboard's
# (layer0 was all on before the cut, and the clipboard holds one sublayer).
complementary() {
  local c
  [[ $(masks "$1" clipboard | wc -l) -eq 2 ]] || fail "$1: the clipboard has not one sublayer of 2 masks"
  for c in ref0 ref1; do
    [[ $(mask_bits "$(mask_of "$1" layers 0 $c)") == \
      "$(mask_bits "$(mask_of "$1" clipboard '' $c)" | tr 01 10)" ]] ||
      fail "$1: layer0's $c mask is not the complement of the clipboard's"
  done
}
# clip_ones FILE: the clipboard's on-pixels, all components.
clip_ones() {
  local c n=0
  for c in ref0 ref1; do n=$((n + $(mask_ones "$(mask_of "$1" clipboard '' $c)"))); done
  echo "$n"
}

case $case in
  box)
    cut_ --box "$box" -o "$dir/a.json"
    [[ -s $dir/a.json ]] || fail "$dir/a.json not written"
    grep -q '^  "ibr_state": 1,$' "$dir/a.json" || fail "a.json: no \"ibr_state\": 1"
    [[ $(top "$dir/a.json" clipboard) == "{" ]] || fail "a.json: the clipboard is $(top "$dir/a.json" clipboard)"
    grep -q '^    "source_layer": 0,$' "$dir/a.json" || fail "a.json: clipboard source_layer is not 0"
    [[ $(layer_names "$dir/a.json") == layer0 ]] || fail "a.json: layers $(layer_names "$dir/a.json" | tr '\n' ' ')"
    [[ $(top "$dir/a.json" active_layer) == 0 ]] || fail "a.json: active_layer $(top "$dir/a.json" active_layer)"
    [[ $(masks "$dir/a.json" layers 0 | wc -l) -eq 2 ]] || fail "a.json: layer0 has not 2 masks"
    if [[ $(masks "$dir/a.json" layers 0 | cut -d ' ' -f 2 | sort -u) == all ]]; then
      fail "a.json: layer0's masks are all \"all\" after a cut"
    fi
    complementary "$dir/a.json"
    [[ $(clip_ones "$dir/a.json") -gt 1000 ]] || fail "a.json: only $(clip_ones "$dir/a.json") pixels cut"
    cut_ --box "$box" --view main -o "$dir/main.json"
    same "$dir/a.json" "$dir/main.json" "--view main"
    no_temp_files "$dir"
    [[ $(find "$dir" -mindepth 1 | wc -l) -eq 2 ]] || fail "other files in $dir: $(ls -A "$dir")"
    ;;
  copy)
    cut_ --box "$box" --copy -o "$dir/c.json"
    [[ $(masks "$dir/c.json" layers 0 | tr '\n' ' ') == "ref0 all ref1 all " ]] ||
      fail "--copy changed layer0's masks: $(masks "$dir/c.json" layers 0 | cut -c 1-40 | tr '\n' ' ')"
    [[ $(top "$dir/c.json" clipboard) == "{" ]] || fail "--copy: no clipboard"
    [[ $(masks "$dir/c.json" clipboard) == "$(masks edit/cut.json clipboard)" ]] ||
      fail "--copy: the clipboard differs from the cut's (edit/cut.json)"
    ;;
  more)
    cut_ --copy --box "$box" -o "$dir/c1.json"
    cut_ --copy --more --box "$box2" -i "$dir/c1.json" -o "$dir/c2.json"
    cut_ --copy --box "$box" --box "$box2" -o "$dir/cu.json"
    same "$dir/c2.json" "$dir/cu.json" "copy A; copy --more B vs copy A+B"
    cut_ --more --box "$box2" -i edit/cut.json -o "$dir/k2.json"
    [[ $(top "$dir/k2.json" clipboard) == "{" ]] || fail "cut --more: no clipboard"
    complementary "$dir/k2.json"
    for c in ref0 ref1; do
      subset "$(mask_bits "$(mask_of edit/cut.json clipboard '' $c)")" \
        "$(mask_bits "$(mask_of "$dir/k2.json" clipboard '' $c)")" ||
        fail "cut --more: the clipboard lost pixels of $c"
    done
    [[ $(clip_ones "$dir/k2.json") -gt $(clip_ones edit/cut.json) ]] ||
      fail "cut --more: the clipboard did not grow ($(clip_ones "$dir/k2.json") vs $(clip_ones edit/cut.json))"
    cut_ --box "$box2" -i edit/cut.json -o "$dir/k3.json"
    [[ $(masks "$dir/k3.json" layers 0) == "$(masks "$dir/k2.json" layers 0)" ]] ||
      fail "cut B after cut A: layer0 differs with and without --more"
    subset "$(mask_bits "$(mask_of edit/cut.json clipboard '' ref0)")" \
      "$(mask_bits "$(mask_of "$dir/k3.json" clipboard '' ref0)")" &&
      fail "cut B without --more: the clipboard still holds A's pixels"
    [[ $(($(clip_ones "$dir/k3.json") + $(clip_ones edit/cut.json))) -eq $(clip_ones "$dir/k2.json") ]] ||
      fail "cut B: $(clip_ones "$dir/k3.json") + cut A: $(clip_ones edit/cut.json) pixels != cut --more: $(clip_ones "$dir/k2.json")"
    ;;
  stats)
    cut_ --box "$box" -o "$dir/s.json" --stats
    mapfile -t lines <"$scratch/stderr"
    [[ ${#lines[@]} -eq 1 ]] || { show "$scratch" >&2; fail "--stats: ${#lines[@]} lines on stderr, expected 1"; }
    line=${lines[0]}
    [[ $line == "{"*"}" ]] || fail "--stats: not a JSON object: $line"
    for key in selected_pixels pixels_tested hits triangles_drawn components_selected \
      references_tested references_reached tiles_reached; do
      [[ $line =~ \"$key\":\ *[0-9]+ ]] || fail "--stats: no integer \"$key\": $line"
    done
    [[ $(stat selected_pixels) -eq 3000 ]] || fail "--box $box: selected_pixels $(stat selected_pixels), expected 60x50"
    # Only the tiles that may reach the box are warped (edit/reach.hpp).
    [[ $(stat pixels_tested) -gt 0 && $(stat pixels_tested) -lt $((2 * npix)) ]] ||
      fail "pixels_tested $(stat pixels_tested), expected some of the $((2 * npix)) on pixels"
    [[ $(stat references_tested) -eq 2 ]] || fail "references_tested $(stat references_tested), expected 2"
    [[ $(stat triangles_drawn) -gt 0 ]] || fail "triangle mode: triangles_drawn 0"
    [[ $(stat hits) -eq $(clip_ones "$dir/s.json") ]] ||
      fail "hits $(stat hits), but the clipboard holds $(clip_ones "$dir/s.json") pixels"
    same "$dir/s.json" edit/cut.json "--stats"
    # Pixel centers: [10, 11] x [10, 11] holds the center of pixel (10, 10) only; the box
    # [10.6, 11.4]^2 none (--allow-empty: no error).
    cut_ --box 10,10,11,11 -o "$dir/one.json" --stats --allow-empty
    [[ $(stat selected_pixels) -eq 1 ]] || fail "--box 10,10,11,11: selected_pixels $(stat selected_pixels), expected 1"
    cut_ --box 10.6,10.6,11.4,11.4 -o "$dir/none.json" --stats --allow-empty
    [[ $(stat selected_pixels) -eq 0 && $(stat hits) -eq 0 ]] ||
      fail "--box 10.6,10.6,11.4,11.4 --allow-empty: $(<"$scratch/stderr")"
    [[ -s $dir/none.json ]] || fail "--allow-empty: no state written"
    # A point-mode state: the z-buffer is splatted, no triangle drawn.
    sed 's/^    "mode": "triangle",$/    "mode": "point",/' edit/copy.json >"$dir/point.json"
    grep -q '"mode": "point"' "$dir/point.json" || fail "point.json: the edit did not apply"
    cut_ --box "$box" -i "$dir/point.json" -o "$dir/p.json" --stats
    [[ $(stat triangles_drawn) -eq 0 && $(stat hits) -gt 0 ]] || fail "point-mode state: $(<"$scratch/stderr")"
    ;;
  selection_png)
    cut_ --box "$box" --save-selection "$dir/sel.png" -o "$dir/s.json"
    [[ -s $dir/sel.png ]] || fail "--save-selection: $dir/sel.png not written"
    [[ $(png_info "$dir/sel.png") == "160 120 8 0" ]] ||
      fail "sel.png: $(png_info "$dir/sel.png") (W H bits type), expected 160 120 8 0 (8-bit gray)"
    same "$dir/s.json" edit/cut.json "--save-selection changed the state"
    same "$dir/sel.png" edit/sel.png "the same --save-selection twice"
    cut_ --mask "$dir/sel.png" -o "$dir/m.json"
    same "$dir/m.json" edit/cut.json "--mask of the box's selection vs the box"
    cut_ --ellipse 80,60,20,15 --polygon '30,30;90,35;60,100' --save-selection "$dir/sel2.png" \
      -o "$dir/s2.json" --stats
    n=$(stat selected_pixels)
    cut_ --mask "$dir/sel2.png" -o "$dir/m2.json" --stats
    [[ $(stat selected_pixels) -eq $n ]] || fail "--mask sel2.png: selected_pixels $(stat selected_pixels), expected $n"
    same "$dir/m2.json" "$dir/s2.json" "--mask of an ellipse + polygon selection vs the shapes"
    no_temp_files "$dir"
    ;;
  shapes)
    # between LO HI KEY
    between() { (($(stat "$3") >= $1 && $(stat "$3") <= $2)) || fail "$shape: $3 $(stat "$3"), expected $1..$2"; }
    shape="--ellipse 80,60,20,15"  # area 300 pi = 942
    cut_ --ellipse 80,60,20,15 -o "$dir/e.json" --stats
    between 900 985 selected_pixels
    e_sel=$(stat selected_pixels) e_hits=$(stat hits)
    ((e_hits > 0)) || fail "$shape: no hit"
    shape="--polygon 30,30;90,35;60,100"  # area 2025
    cut_ --polygon '30,30;90,35;60,100' -o "$dir/p.json" --stats
    between 1950 2100 selected_pixels
    p_sel=$(stat selected_pixels) p_hits=$(stat hits)
    ((p_hits > 0)) || fail "$shape: no hit"
    shape="the union"
    cut_ --ellipse 80,60,20,15 --polygon '30,30;90,35;60,100' -o "$dir/u.json" --stats
    u_sel=$(stat selected_pixels) u_hits=$(stat hits)
    ((u_sel >= e_sel && u_sel >= p_sel && u_sel <= e_sel + p_sel)) ||
      fail "union: selected_pixels $u_sel, ellipse $e_sel, polygon $p_sel"
    ((u_sel < e_sel + p_sel)) || fail "union: the shapes overlap, yet $u_sel = $e_sel + $p_sel"
    ((u_hits >= e_hits && u_hits >= p_hits)) || fail "union: hits $u_hits, ellipse $e_hits, polygon $p_hits"
    shape="--scissors"  # around the front-left plate, along its rim
    cut_ --scissors '45,70;70,62;75,75;50,85' -o "$dir/s.json" --stats
    (($(stat selected_pixels) > 100 && $(stat hits) > 0)) || fail "--scissors: $(<"$scratch/stderr")"
    cut_ --box 100,90,40,40 -o "$dir/b.json"
    same "$dir/b.json" edit/cut.json "--box with its corners swapped"
    cut_ --box "$box" --box "$box" -o "$dir/bb.json"
    same "$dir/bb.json" edit/cut.json "--box given twice"
    ;;
  deterministic)
    cut_ --box "$box" --ellipse 120,40,15,10 -o "$dir/a.json"
    cut_ --box "$box" --ellipse 120,40,15,10 -o "$dir/b.json"
    same "$dir/a.json" "$dir/b.json" "the same cut twice"
    cut_ --box "$box" --ellipse 120,40,15,10 -o -
    cp -- "$scratch/stdout" "$dir/stdout.json"
    same "$dir/stdout.json" "$dir/a.json" "-o - vs -o FILE"
    LP_NUM_THREADS=1 cut_ --box "$box" --ellipse 120,40,15,10 -o "$dir/t1.json"
    same "$dir/t1.json" "$dir/a.json" "LP_NUM_THREADS=1 vs the default"
    ;;
  inputs_unchanged)
    cp -- edit/copy.json "$dir/in.json"
    cp -- edit/sel.png "$dir/sel.png"
    sums() { md5sum -- "$dir/in.json" "$dir/sel.png" synth/dining/*; ls -l --time-style=+%s.%N -- "$dir/in.json" "$dir/sel.png" synth/dining; }
    sums >"$scratch/before"
    cut_ -i "$dir/in.json" --box "$box" -o "$dir/1.json"
    cut_ -i "$dir/in.json" --copy --more --mask "$dir/sel.png" -o "$dir/2.json"
    paste_ -i "$dir/in.json" -o "$dir/3.json"
    run_capture "$scratch" "$ibr_render" -s "$scene" -i "$dir/in.json" -o "$dir/4.png"
    expect_rc 0 "$scratch" "ibr-render -i"
    "$ibr_cut" -s "$scene" -i - --box "$box" -o "$dir/5.json" <"$dir/in.json" || fail "ibr-cut -i - failed"
    sums >"$scratch/after"
    diff "$scratch/before" "$scratch/after" >&2 || fail "inputs changed"
    ;;
  keeps_output)
    printf 'precious\n' >"$dir/out.json"
    printf 'precious\n' >"$dir/sel.png"
    # fails CODE TOOL ARGS...
    fails() {
      local code=$1 bin=$ibr_cut
      [[ $2 == paste ]] && bin=$ibr_paste
      shift 2
      run_capture "$scratch" "$bin" -s "$scene" "$@"
      expect_rc "$code" "$scratch" "$bin $*"
    }
    s=(--save-selection "$dir/sel.png")
    fails 1 cut --box 10.1,10.1,10.2,10.2 "${s[@]}" -o "$dir/out.json"
    fails 1 cut --box 1000,1000,2000,2000 "${s[@]}" -o "$dir/out.json"
    fails 1 cut --box "$box" -i edit/mask_short.json "${s[@]}" -o "$dir/out.json"
    fails 1 cut --box 120,95,150,115 -i edit/paste.json "${s[@]}" -o "$dir/out.json"
    fails 1 paste -o "$dir/out.json"
    fails 1 paste -i edit/cut.json --name layer0 -o "$dir/out.json"
    for f in out.json sel.png; do
      [[ $(<"$dir/$f") == precious ]] || fail "$dir/$f was modified by a failed command"
    done
    no_temp_files "$dir"
    [[ $(find "$dir" -mindepth 1 | wc -l) -eq 2 ]] || fail "files appeared in $dir: $(ls -A "$dir")"
    ;;
  render)
    render -o "$dir/initial.png"
    render -i edit/cut.json -o "$dir/cut.png"
    [[ $(png_info "$dir/cut.png") == "160 120 8 6" ]] || fail "cut.png: $(png_info "$dir/cut.png")"
    if cmp -s -- "$dir/initial.png" "$dir/cut.png"; then fail "the cut state renders like the initial state"; fi
    render -i edit/copy.json -o "$dir/copy.png"
    same "$dir/copy.png" "$dir/initial.png" "render of the --copy state vs the initial state"
    ;;
  paste_layers)
    paste_ -i edit/cut.json -o "$dir/p.json"
    [[ $(layer_names "$dir/p.json" | tr '\n' ' ') == "layer0 layer1 " ]] ||
      fail "p.json: layers $(layer_names "$dir/p.json" | tr '\n' ' '), expected layer0 layer1"
    [[ $(top "$dir/p.json" active_layer) == 1 ]] || fail "p.json: active_layer $(top "$dir/p.json" active_layer), expected 1"
    [[ $(masks "$dir/p.json" layers 1) == "$(masks edit/cut.json clipboard)" ]] ||
      fail "p.json: layer1's masks are not the clipboard's"
    [[ $(masks "$dir/p.json" layers 0) == "$(masks edit/cut.json layers 0)" ]] || fail "p.json: layer0 changed"
    [[ $(section "$dir/p.json" clipboard) == "$(section edit/cut.json clipboard)" ]] ||
      fail "p.json: the clipboard changed"
    for f in views render scenes components; do
      [[ $(section "$dir/p.json" $f) == "$(section edit/cut.json $f)" ]] || fail "p.json: $f changed"
    done
    # The layer's transform is the one it was cut with (identity): nothing moved.
    identity='"world_from_object":[[1.0,0.0,0.0,0.0],[0.0,1.0,0.0,0.0],[0.0,0.0,1.0,0.0],[0.0,0.0,0.0,1.0]]'
    [[ $(section "$dir/p.json" layers | tr -d ' \n' | grep -o -F -- "$identity" | wc -l) -eq 2 ]] ||
      fail "p.json: the two layers' world_from_object are not the identity"
    # The fixture's edit/paste.json: the same paste, --name plates.
    [[ $(layer_names edit/paste.json | tr '\n' ' ') == "layer0 plates " ]] ||
      fail "--name plates: layers $(layer_names edit/paste.json | tr '\n' ' ')"
    [[ $(sed 's/"name": "plates"/"name": "layer1"/' edit/paste.json) == "$(<"$dir/p.json")" ]] ||
      fail "--name plates: edit/paste.json differs from p.json in more than the name"
    paste_ -i "$dir/p.json" -o "$dir/p2.json"
    [[ $(layer_names "$dir/p2.json" | tr '\n' ' ') == "layer0 layer1 layer2 " ]] ||
      fail "second paste: layers $(layer_names "$dir/p2.json" | tr '\n' ' ')"
    [[ $(top "$dir/p2.json" active_layer) == 2 ]] || fail "second paste: active_layer $(top "$dir/p2.json" active_layer)"
    cp -- "$dir/p.json" "$dir/inplace.json"
    paste_ -i "$dir/inplace.json" -o "$dir/inplace.json"
    same "$dir/inplace.json" "$dir/p2.json" "paste in place (-i X -o X)"
    no_temp_files "$dir"
    ;;
  paste_pipe)
    "$ibr_cut" -s "$scene" --box "$box" -o - 2>"$scratch/err1" |
      "$ibr_paste" -s "$scene" -i - --name plates -o "$dir/pipe.json" 2>"$scratch/err2"
    rcs=("${PIPESTATUS[@]}")
    [[ ${rcs[*]} == "0 0" ]] || { cat "$scratch/err1" "$scratch/err2" >&2; fail "cut | paste: exit status ${rcs[*]}"; }
    [[ ! -s $scratch/err1 && ! -s $scratch/err2 ]] || { cat "$scratch/err1" "$scratch/err2" >&2; fail "cut | paste printed on stderr"; }
    same "$dir/pipe.json" edit/paste.json "cut -o - | paste -i - vs files"
    paste_ -i edit/cut.json --name plates -o -
    same "$scratch/stdout" edit/paste.json "ibr-paste -o - vs -o FILE"
    ;;
  paste_render)
    render -o "$dir/initial.png"
    render -i edit/paste.json -o "$dir/paste.png"
    same "$dir/paste.png" "$dir/initial.png" "render of cut + paste vs the initial state"
    render --mode point -o "$dir/initial_point.png"
    render --mode point -i edit/paste.json -o "$dir/paste_point.png"
    same "$dir/paste_point.png" "$dir/initial_point.png" "point mode: render of cut + paste vs the initial state"
    ;;
  whole)
    cut_ --box "$box" -o "$dir/plain.json" --stats
    plain=$(stat hits)
    cut_ --box "$box" --whole -o "$dir/whole.json" --stats
    whole=$(stat hits)
    grown=$(stat whole_grown)
    ((grown > 0 && whole >= plain)) || fail "--whole: hits $whole (plain $plain), grown $grown"
    cut_ --box "$box" --whole --whole-limit 0 -o "$dir/limit0.json" --stats
    (($(stat whole_grown) <= grown)) || fail "--whole-limit 0 grew more than the default"
    cut_ --box "$box" --whole --threads 1 -o "$dir/t1.json"
    cut_ --box "$box" --whole --threads 2 -o "$dir/t2.json"
    same "$dir/t1.json" "$dir/t2.json" "--whole at --threads 1 and 2"
    cut_ --box "$box" --from-ref ref0 -o "$dir/ref0.json"
    same "$dir/ref0.json" "$dir/plain.json" "--from-ref ref0 vs --view main"
    cut_ --ref-mask ref1=edit/sel.png -o "$dir/refmask.json" --stats
    [[ $(stat hits) -gt 0 ]] || fail "--ref-mask: no hit"
    [[ $(masks "$dir/refmask.json" clipboard | awk '$1 == "ref0" { print $2 }') == none ]] ||
      fail "--ref-mask ref1 took pixels of ref0"
    # A mask of a reference the state disables takes nothing: an error, no state written.
    sed 's/"disabled": \[\]/"disabled": ["ref1"]/' "$dir/plain.json" >"$dir/disabled.json"
    run_capture "$scratch" "$ibr_cut" -s "$scene" -i "$dir/disabled.json" \
      --ref-mask ref1=edit/sel.png -o "$dir/never.json"
    expect_rc 1 "$scratch" "--ref-mask of a disabled reference"
    grep -q 'reference "ref1" is disabled in the state' "$scratch/stderr" ||
      { show "$scratch" >&2; fail "--ref-mask of a disabled reference: no clear message"; }
    [[ ! -e $dir/never.json ]] || fail "--ref-mask of a disabled reference wrote a state"
    # A second cut through the hole: what lies behind the cut pixels is not hit.
    "$ibr_cut" -s "$scene" -i "$dir/whole.json" --box "$box" --more --allow-empty \
      -o "$dir/more.json" --stats 2>"$scratch/stderr" || fail "--more through the hole failed"
    [[ $(stat removed_pixels_drawn) -gt 0 ]] || fail "--more: the removed pixels were not drawn"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: $case"
