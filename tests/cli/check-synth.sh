#!/usr/bin/env bash
# check-synth.sh IBR_SYNTH CASE [IBR_SCENE | IBR_INFO]   (run in the fixture folder, after
# make-synth-fixtures.sh; IBR_SCENE for many_views, IBR_INFO for depth_noise)
#
#   list           --list prints the four scenes with their objects, nothing on stderr
#   ground_truth   --render CAM -o gt.exr --aov Z,object: an OpenEXR file with channels
#                  R, G, B, A, Z, object; without --aov only R, G, B, A; -o gt.png: an 8-bit
#                  RGBA PNG of the camera's size
#   without        --render CAM --without plate0 writes an image that differs from the full
#                  scene's; --without plate0,cup (a list) works too
#   deterministic  the same --render twice gives the same bytes, PNG and EXR (the EXR runs
#                  straddle a second, so a time stamp in the header shows)
#   many_views     --views 256 --layout arc at 64x48: 256 components ref0..ref255 whose
#                  files all exist, a scene ibr-scene --check accepts
#   layout_front   --layout front writes the same bytes as no --layout; arc and walk differ
#                  from it and from each other
#   depth_noise    --depth-noise mvs: the same bytes twice; another --seed other depths; the
#                  exact depth kept as VIEW_depth_exact.exr, the same bytes as a run without
#                  noise writes as VIEW_depth.exr; colors untouched; the manifest's
#                  depth_uncertainty, which ibr-info (IBR_INFO) shows
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -ge 2 ]] || { echo "usage: check-synth.sh IBR_SYNTH CASE [IBR_SCENE]" >&2; exit 2; }
ibr_synth=$1
case=$2
ibr_scene=${3:-}
cam=synth/cam/ok.json
dir=out/synth-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

# ok COMMAND...: runs COMMAND; exit 0, nothing on stdout or stderr.
ok() {
  run_capture "$scratch" "$@"
  expect_rc 0 "$scratch" "$(basename -- "$1") ${*:2}"
  [[ ! -s $scratch/stdout && ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "printed: $*"; }
}
channels() { exr_channels "$1" | sort | tr '\n' ' '; }

case $case in
  list)
    run_capture "$scratch" "$ibr_synth" --list
    expect_rc 0 "$scratch" "ibr-synth --list"
    [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "--list printed on stderr"; }
    mapfile -t lines <"$scratch/stdout"
    [[ ${#lines[@]} -eq 4 ]] || { show "$scratch" >&2; fail "--list: ${#lines[@]} lines, expected 4"; }
    names=()
    for l in "${lines[@]}"; do
      [[ $l =~ ^([a-z]+):(\ [a-z_0-9]+)+$ ]] || { show "$scratch" >&2; fail "--list: unexpected line: $l"; }
      names+=("${BASH_REMATCH[1]}")
    done
    [[ ${names[*]} == "dining teapot statue office" ]] || fail "--list: scenes ${names[*]}"
    [[ " ${lines[0]} " == *" plate0 "* && " ${lines[0]} " == *" teapot "* ]] || fail "dining lacks plate0/teapot"
    [[ " ${lines[1]} " == *" lid "* && " ${lines[1]} " == *" spout "* ]] || fail "teapot lacks lid/spout"
    ;;
  ground_truth)
    ok "$ibr_synth" dining --render "$cam" -o "$dir/gt.exr" --aov Z,object
    [[ $(head -c 4 "$dir/gt.exr" | od -An -tx1 | tr -d ' \n') == 762f3101 ]] || fail "gt.exr is not an OpenEXR file"
    grep -aq object "$dir/gt.exr" || fail "gt.exr: no \"object\" in the header"
    [[ $(channels "$dir/gt.exr") == "A B G R Z object " ]] ||
      fail "gt.exr: channels $(channels "$dir/gt.exr"), expected A B G R Z object"
    ok "$ibr_synth" dining --render "$cam" -o "$dir/plain.exr"
    [[ $(channels "$dir/plain.exr") == "A B G R " ]] ||
      fail "plain.exr: channels $(channels "$dir/plain.exr"), expected A B G R"
    ok "$ibr_synth" dining --render "$cam" -o "$dir/gt.png"
    [[ $(png_info "$dir/gt.png") == "160 120 8 6" ]] ||
      fail "gt.png: $(png_info "$dir/gt.png"), expected 160x120 8-bit RGBA (160 120 8 6)"
    no_temp_files "$dir"
    ;;
  without)
    ok "$ibr_synth" dining --render "$cam" -o "$dir/all.png"
    ok "$ibr_synth" dining --render "$cam" -o "$dir/no_plate.png" --without plate0
    ok "$ibr_synth" dining --render "$cam" -o "$dir/no_plate_cup.png" --without plate0,cup
    for f in no_plate no_plate_cup; do
      [[ $(png_info "$dir/$f.png") == "160 120 8 6" ]] || fail "$f.png: $(png_info "$dir/$f.png")"
    done
    if cmp -s "$dir/all.png" "$dir/no_plate.png"; then fail "--without plate0 changed nothing"; fi
    if cmp -s "$dir/no_plate.png" "$dir/no_plate_cup.png"; then fail "--without plate0,cup = --without plate0"; fi
    ;;
  deterministic)
    ok "$ibr_synth" dining --render "$cam" -o "$dir/a.png"
    ok "$ibr_synth" dining --render "$cam" -o "$dir/a.exr" --aov Z,object
    wait_next_second
    ok "$ibr_synth" dining --render "$cam" -o "$dir/b.png"
    ok "$ibr_synth" dining --render "$cam" -o "$dir/b.exr" --aov Z,object
    cmp -- "$dir/a.png" "$dir/b.png" >&2 || fail "two runs gave different PNGs"
    exr_mask_date "$dir/a.exr" "$dir/a.masked"
    exr_mask_date "$dir/b.exr" "$dir/b.masked"
    cmp -- "$dir/a.masked" "$dir/b.masked" >&2 || fail "two runs gave different EXR pixels or header"
    cmp -- "$dir/a.exr" "$dir/b.exr" >&2 ||
      fail "two runs a second apart gave different EXR bytes (only the capDate time stamp differs)"
    ;;
  many_views)
    [[ -n $ibr_scene ]] || fail "many_views needs IBR_SCENE"
    ok "$ibr_synth" office -o "$dir/arc" --views 256 --layout arc --size 64x48 -q
    n=$(grep -cE '^ *"name": "ref[0-9]+",?$' "$dir/arc/scene.json")
    [[ $n -eq 256 ]] || fail "$n components, expected 256"
    grep -qE '"name": "ref255"' "$dir/arc/scene.json" || fail "no component ref255"
    for k in 0 128 255; do
      for f in "ref$k.png" "ref${k}_depth.exr" "ref${k}_object.exr"; do
        [[ -s $dir/arc/$f ]] || fail "no $f"
      done
    done
    [[ $(ls -- "$dir/arc" | wc -l) -eq $((3 * 256 + 1)) ]] || fail "not 3 files a view + scene.json"
    [[ $(png_info "$dir/arc/ref255.png") == "64 48 8 2" ]] ||
      fail "ref255.png: $(png_info "$dir/arc/ref255.png"), expected 64x48 8-bit RGB (64 48 8 2)"
    run_capture "$scratch" "$ibr_scene" --check "$dir/arc/scene.json"
    expect_rc 0 "$scratch" "ibr-scene --check"
    no_temp_files "$dir/arc"
    ;;
  layout_front)
    ok "$ibr_synth" statue -o "$dir/default" --views 5 --size 64x48 -q
    ok "$ibr_synth" statue -o "$dir/front" --views 5 --size 64x48 --layout front -q
    ok "$ibr_synth" statue -o "$dir/arc" --views 5 --size 64x48 --layout arc -q
    ok "$ibr_synth" statue -o "$dir/walk" --views 5 --size 64x48 --layout walk -q
    diff -r -- "$dir/default" "$dir/front" >&2 || fail "--layout front differs from the default"
    for a in "default arc" "default walk" "arc walk"; do
      set -- $a
      if cmp -s "$dir/$1/scene.json" "$dir/$2/scene.json"; then fail "$1 and $2: same scene.json"; fi
      if cmp -s "$dir/$1/ref3.png" "$dir/$2/ref3.png"; then fail "$1 and $2: same ref3.png"; fi
    done
    ;;
  depth_noise)
    ibr_info=${3:-}
    [[ -n $ibr_info ]] || fail "depth_noise needs IBR_INFO"
    ok "$ibr_synth" statue -o "$dir/exact" --views 2 --size 64x48 -q
    ok "$ibr_synth" statue -o "$dir/a" --views 2 --size 64x48 --depth-noise mvs -q
    ok "$ibr_synth" statue -o "$dir/b" --views 2 --size 64x48 --depth-noise mvs -q
    ok "$ibr_synth" statue -o "$dir/c" --views 2 --size 64x48 --depth-noise mvs --seed 2 -q
    for v in ref0 ref1; do
      cmp -- "$dir/a/${v}_depth.exr" "$dir/b/${v}_depth.exr" >&2 || fail "$v: two runs, other depths"
      if cmp -s "$dir/a/${v}_depth.exr" "$dir/c/${v}_depth.exr"; then fail "$v: --seed 2, same depth"; fi
      if cmp -s "$dir/a/${v}_depth.exr" "$dir/exact/${v}_depth.exr"; then fail "$v: no noise"; fi
      cmp -- "$dir/a/${v}_depth_exact.exr" "$dir/exact/${v}_depth.exr" >&2 ||
        fail "$v: the exact depth kept differs from a run without noise"
      cmp -- "$dir/a/$v.png" "$dir/exact/$v.png" >&2 || fail "$v: the noise changed the colors"
    done
    [[ ! -e $dir/exact/ref0_depth_exact.exr ]] || fail "no noise, yet an exact depth file"
    grep -q '"depth_uncertainty"' "$dir/a/scene.json" || fail "no depth_uncertainty in the manifest"
    if grep -q '"depth_uncertainty"' "$dir/exact/scene.json"; then fail "exact, yet uncertain"; fi
    run_capture "$scratch" "$ibr_info" -s "$dir/a/scene.json"
    expect_rc 0 "$scratch" "ibr-info -s a noisy scene"
    [[ $(grep -c '^    depth sigma 0 + 0.0025 z + 0 z^2, step 0$' "$scratch/stdout") == 2 ]] ||
      { show "$scratch" >&2; fail "ibr-info does not show both references' depth sigma"; }
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: ibr-synth $case"
