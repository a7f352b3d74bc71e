#!/usr/bin/env bash
# check-references.sh BIN_DIR CASE   (run in the fixture folder; BIN_DIR holds the ibr tools)
#
# --references (docs/design.md §7.2) on an ibr-synth dining capture of 64 hand-held arc views
# of 96x72 (written by the case) and its packed copy:
#   render   the default is auto; --stats reports components_selected: a few for auto, 64 for
#            all, N for a count, the named ones for names; the packed copy renders auto
#            byte-identical (cmp) from a reference camera and a novel one
#   cut      ibr-cut with --references auto and all writes the same state bytes (edits classify
#            every reference, whatever the display draws); its --stats counts the references
#            tested (64) and reached; the packed copy's cut state has the same layers
#   edits    every editing tool on the 64 views and on the packed copy, each of ibr-cut
#            (--copy too), ibr-paint and ibr-relight (light that reaches references the view
#            does not draw) with --references auto, all, 2 and ref7,ref3: exit 0 and the same
#            state bytes for all four (their man pages: the state written is the same whatever
#            --references); then ibr-paste, ibr-layer, ibr-skin and ibr-import on the results
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-references.sh BIN_DIR render|cut" >&2; exit 2; }
bin=$1
case=$2
dir=out/references-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

stat() {  # stat KEY: the integer KEY of the last --stats line
  local v
  v=$(grep -o "\"$1\":[0-9]*" "$scratch/stderr" | head -n 1 | cut -d: -f2)
  [[ -n $v ]] || { show "$scratch" >&2; fail "--stats: no \"$1\""; }
  echo "$v"
}

run_ok "ibr-synth" "$bin/ibr-synth" dining -o "$dir/src" --views 64 --layout arc --size 96x72 -q
src=$dir/src/scene.json
run_ok "ibr-scene --pack" "$bin/ibr-scene" --pack "$src" -o "$dir/packed" -q
packed=$dir/packed/scene.json
cat >"$dir/novel.json" <<'JSON'
{"look_at": {"eye": [0.4, 1.7, 1.6], "target": [0, 0.9, -0.55], "up": [0, 1, 0], "fov_deg": 55},
 "width": 96, "height": 72}
JSON

case $case in
  render)
    render() { run_ok "ibr-render $*" "$bin/ibr-render" -s "$src" --stats "$@"; }
    render --from-ref ref7 -o "$dir/default.png"
    render --from-ref ref7 -o "$dir/auto.png" --references auto
    cmp -s "$dir/default.png" "$dir/auto.png" || fail "the default is not --references auto"
    n=$(stat components_selected)
    [[ $n -ge 1 && $n -le 8 ]] || fail "auto chose $n of 64 references, expected a few"
    [[ $(stat components_loaded) -eq $n ]] || fail "auto loaded more than it chose"
    [[ $(stat candidates) -eq 64 ]] || fail "candidates $(stat candidates), expected 64"
    render --from-ref ref7 -o "$dir/all.png" --references all
    [[ $(stat components_selected) -eq 64 ]] || fail "all: $(stat components_selected) drawn"
    render --from-ref ref7 -o "$dir/two.png" --references 2
    [[ $(stat components_selected) -eq 2 ]] || fail "--references 2: $(stat components_selected)"
    render --from-ref ref7 -o "$dir/named.png" --references ref7,ref3
    [[ $(stat components_loaded) -eq 2 ]] || fail "--references ref7,ref3: $(stat components_loaded)"
    for cam in "--from-ref ref7" "--camera $dir/novel.json"; do
      # shellcheck disable=SC2086
      run_ok "ibr-render source" "$bin/ibr-render" -s "$src" $cam -o "$dir/a.png"
      # shellcheck disable=SC2086
      run_ok "ibr-render packed" "$bin/ibr-render" -s "$packed" $cam -o "$dir/b.png"
      cmp -s "$dir/a.png" "$dir/b.png" || fail "$cam: the packed copy renders differently"
    done
    ;;
  cut)
    cut_() { run_ok "ibr-cut $*" "$bin/ibr-cut" --stats --box 30,25,70,55 "$@"; }
    cut_ -s "$src" --view 0 -o "$dir/auto.json"
    [[ $(stat references_tested) -eq 64 ]] || fail "references_tested $(stat references_tested)"
    reached=$(stat references_reached)
    [[ $reached -gt $(stat components_selected) ]] ||
      fail "only the $reached drawn references were classified"
    cut_ -s "$src" -o "$dir/all.json" --references all
    cmp -s "$dir/auto.json" "$dir/all.json" || fail "--references all changed the cut state"
    cut_ -s "$packed" -o "$dir/packed.json"
    strip() { sed '/^  "scenes": \[$/,/^  \],\{0,1\}$/d' "$1"; }
    [[ $(strip "$dir/auto.json") == "$(strip "$dir/packed.json")" ]] ||
      fail "the packed copy's cut differs (but for its scene)"
    ;;
  edits)
    for scene in "$src" "$packed"; do
      for tool in "cut --box 30,25,70,55" "cut --copy --box 30,25,70,55" \
        "paint --color #00ff00 --box 0,0,96,72" \
        "relight --add --direction 0,1,0 --box 0,0,96,72" \
        "relight --subtract --light-color #000000 --direction-from 48,60 --stroke 10,60;90,60"; do
        read -r -a args <<<"$tool"
        name=${args[0]}
        for choice in auto all 2 ref7,ref3; do
          run_ok "ibr-$tool --references $choice" "$bin/ibr-$name" -s "$scene" "${args[@]:1}" \
            --references "$choice" -o "$dir/$name-$choice.json"
          cmp -s "$dir/$name-auto.json" "$dir/$name-$choice.json" ||
            fail "ibr-$tool: --references $choice wrote another state than auto"
        done
      done
      run_ok "ibr-cut --copy" "$bin/ibr-cut" -s "$scene" --copy --box 30,25,70,55 -o "$dir/copied.json"
      run_ok "ibr-paste" "$bin/ibr-paste" -s "$scene" -i "$dir/copied.json" -o "$dir/pasted.json"
      run_ok "ibr-layer move" "$bin/ibr-layer" -s "$scene" -i "$dir/pasted.json" \
        -o "$dir/moved.json" move --translate 0.1,0,0
      run_ok "ibr-skin" "$bin/ibr-skin" -s "$scene" -i "$dir/moved.json" -o "$dir/skin.json" \
        --threshold 0.95
      run_ok "ibr-import" "$bin/ibr-import" -s "$scene" -i "$dir/skin.json" --from "$scene" \
        --from-state "$dir/copied.json" -o "$dir/imported.json"
      run_ok "ibr-relight imported" "$bin/ibr-relight" -s "$scene" -i "$dir/imported.json" --add \
        --direction 0,1,0 --box 0,0,96,72 --references all -o "$dir/imported-lit.json"
    done
    ;;
  *)
    fail "unknown case $case"
    ;;
esac
exit 0
