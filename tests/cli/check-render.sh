#!/usr/bin/env bash
# check-render.sh IBR_RENDER CASE [ARG...]   (run in the fixture folder, after
# make-synth-fixtures.sh; the scene is synth/dining, 2 components of 160x120)
#
#   mode M                 --mode M (point | line | triangle) writes an 8-bit RGBA PNG of
#                          the camera's size; nothing printed
#   aov                    an EXR has channels R, G, B, A; with --aov Z,component,source,layer
#                          those four more
#   stats                  --stats prints one line on stderr: a JSON object with the counters
#                          and the "ms" times
#   options                --width/--height, --magnify/--zoom/--size, --supersample,
#                          --fill-holes, --blend weighted, --shade-components, --point-size,
#                          --threshold 1 give images of the expected size
#   economy_disable        --disable ref1 loads one component less (docs/design.md §7)
#   economy_unread         a disabled component is not read from disk: its files deleted,
#                          the render still succeeds
#   economy_aov            aov_readbacks is 0 without --aov and > 0 with it
#   economy_point          point mode builds no triangle; triangle mode does
#   deterministic F M      the same command twice gives the same bytes (format F = png | exr,
#                          mode M); the EXR runs straddle a second, so a time stamp shows
#   cache                  --cache DIR: the first render stores there (cache_loads 0), the
#                          second reads (cache_loads > 0), both the bytes of a render without;
#                          a failed render makes no folder
#   threads M              LP_NUM_THREADS=1, --threads 1, --threads 3 and the default thread
#                          count give the same PNG and the same EXR (time stamps masked), mode M
#   size                   --size WxH gives a WxH image, the same bytes as --width W --height H;
#                          with --magnify, the magnified image's size
#   from_ref               --from-ref ref0 renders like the state's main view (ref0's camera),
#                          --from-ref 1 like --from-ref ref1, at ref1's size; a point-mode
#                          self-view of ref1 alone has ref1's own color bytes at every pixel it
#                          covers (alpha 255), and covers most of the image
#   keeps_output           failed renders leave an existing output file as it was
#   far_camera             display cameras 1e20 .. 1e308 units away (float positions inf or
#                          NaN) render in every mode, exit 0 and a PNG of their size (the
#                          sanitizer suite: no undefined behaviour on the way)
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -ge 2 ]] || { echo "usage: check-render.sh IBR_RENDER CASE [ARG...]" >&2; exit 2; }
ibr_render=$1
case=$2
shift 2
scene=synth/dining/scene.json
cam=synth/cam/ok.json
dir=out/render-$case${1:+-$1}${2:+-$2}
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch
all_aovs=Z,component,source,layer

# render ARGS...: ibr-render -s SCENE --camera CAM ARGS...; exit 0 and nothing printed
# (stderr is kept in $scratch/stderr for --stats).
render() {
  run_capture "$scratch" "$ibr_render" -s "$scene" --camera "$cam" "$@"
  expect_rc 0 "$scratch" "ibr-render $*"
  [[ ! -s $scratch/stdout ]] || { show "$scratch" >&2; fail "ibr-render $*: printed on stdout"; }
  if [[ " $* " != *" --stats "* && -s $scratch/stderr ]]; then
    show "$scratch" >&2
    fail "ibr-render $*: printed on stderr"
  fi
}
# stat KEY: the counter KEY of the last --stats render.
stat() {
  local v
  v=$(json_int "$scratch/stderr" "$1")
  [[ -n $v ]] || { show "$scratch" >&2; fail "--stats: no \"$1\""; }
  echo "$v"
}
expect_png() {  # FILE W H
  [[ -s $1 ]] || fail "$1 not written"
  [[ $(png_info "$1") == "$2 $3 8 6" ]] || fail "$1: $(png_info "$1") (W H bits type), expected $2 $3 8 6"
}
channels() { exr_channels "$1" | sort | tr '\n' ' '; }

case $case in
  mode)
    mode=$1
    render --mode "$mode" -o "$dir/$mode.png"
    expect_png "$dir/$mode.png" 160 120
    no_temp_files "$dir"
    [[ $(find "$dir" -mindepth 1 | wc -l) -eq 1 ]] || fail "other files in $dir: $(ls -A "$dir")"
    ;;
  aov)
    render -o "$dir/plain.exr"
    [[ $(head -c 4 "$dir/plain.exr" | od -An -tx1 | tr -d ' \n') == 762f3101 ]] || fail "plain.exr is not an OpenEXR file"
    [[ $(channels "$dir/plain.exr") == "A B G R " ]] || fail "plain.exr: channels $(channels "$dir/plain.exr")"
    render -o "$dir/aov.exr" --aov "$all_aovs"
    for name in Z component source layer; do
      grep -aq "$name" "$dir/aov.exr" || fail "aov.exr: no \"$name\" in the header"
    done
    [[ $(channels "$dir/aov.exr") == "A B G R Z component layer source " ]] ||
      fail "aov.exr: channels $(channels "$dir/aov.exr"), expected A B G R Z component layer source"
    render --mode point -o "$dir/point.exr" --aov source
    [[ $(channels "$dir/point.exr") == "A B G R source " ]] || fail "point.exr: channels $(channels "$dir/point.exr")"
    no_temp_files "$dir"
    ;;
  stats)
    render -o "$dir/out.png" --stats
    mapfile -t lines <"$scratch/stderr"
    [[ ${#lines[@]} -eq 1 ]] || { show "$scratch" >&2; fail "--stats: ${#lines[@]} lines on stderr, expected 1"; }
    line=${lines[0]}
    [[ $line == "{"*"}" ]] || fail "--stats: not a JSON object: $line"
    for key in components_loaded pixels_warped points_drawn triangles_built triangles_drawn \
      triangles_skin triangles_culled aov_readbacks; do
      [[ $line =~ \"$key\":\ *[0-9]+ ]] || fail "--stats: no integer \"$key\": $line"
    done
    [[ $line =~ \"ms\":\ *\{[^}]*\} ]] || fail "--stats: no \"ms\" object: $line"
    [[ $(tr -cd '{' <<<"$line" | wc -c) -eq $(tr -cd '}' <<<"$line" | wc -c) ]] || fail "unbalanced JSON"
    [[ $(stat components_loaded) -eq 2 ]] || fail "components_loaded $(stat components_loaded), expected 2"
    [[ $(stat pixels_warped) -gt 0 && $(stat triangles_drawn) -gt 0 ]] || fail "nothing warped or drawn: $line"
    expect_png "$dir/out.png" 160 120
    ;;
  options)
    render -o "$dir/w80.png" --width 80
    expect_png "$dir/w80.png" 80 60
    render -o "$dir/h60.png" --height 60
    expect_png "$dir/h60.png" 80 60
    render -o "$dir/w64h64.png" --width 64 --height 64
    expect_png "$dir/w64h64.png" 64 64
    render -o "$dir/mag.png" --magnify 80,60 --zoom 4 --size 64x48
    expect_png "$dir/mag.png" 64 48
    render -o "$dir/mag_default.png" --magnify 80,60
    expect_png "$dir/mag_default.png" 160 120
    render -o "$dir/ss.png" --supersample 2 --fill-holes --blend weighted --shade-components
    expect_png "$dir/ss.png" 160 120
    render -o "$dir/pt.png" --mode point --point-size 2 --blend weighted --fill-holes
    expect_png "$dir/pt.png" 160 120
    render -o "$dir/t1.png" --threshold 1 -q
    expect_png "$dir/t1.png" 160 120
    if cmp -s "$dir/ss.png" "$dir/t1.png"; then fail "--supersample 2 ... and --threshold 1 gave the same image"; fi
    render -o "$dir/default_cam.png"   # without --camera: the first component's camera
    ;;
  size)
    render -o "$dir/s.png" --size 64x40
    expect_png "$dir/s.png" 64 40
    render -o "$dir/wh.png" --width 64 --height 40
    cmp -- "$dir/s.png" "$dir/wh.png" >&2 || fail "--size 64x40 vs --width 64 --height 40"
    render -o "$dir/mag.png" --magnify 80,60 --size 50x30
    expect_png "$dir/mag.png" 50 30
    ;;
  from_ref)
    # Without --camera (render() passes one): the binary itself.
    ref() {
      run_capture "$scratch" "$ibr_render" -s "$scene" "$@"
      expect_rc 0 "$scratch" "ibr-render $*"
      [[ ! -s $scratch/stdout && ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "ibr-render $*: printed"; }
    }
    ref -o "$dir/main.png"
    ref -o "$dir/ref0.png" --from-ref ref0
    cmp -- "$dir/ref0.png" "$dir/main.png" >&2 || fail "--from-ref ref0 vs the main view (ref0's camera)"
    ref -o "$dir/ref1.png" --from-ref ref1
    ref -o "$dir/one.png" --from-ref 1
    cmp -- "$dir/one.png" "$dir/ref1.png" >&2 || fail "--from-ref 1 vs --from-ref ref1"
    if cmp -s -- "$dir/ref1.png" "$dir/ref0.png"; then fail "--from-ref ref1 rendered like ref0"; fi
    ref -o "$dir/self.png" --from-ref ref1 --mode point --disable ref0
    expect_png "$dir/self.png" 160 120
    color=$(sed -nE 's/.*"color": *"([^"]*ref1[^"]*)".*/\1/p' "$scene" | head -n 1)
    [[ -n $color ]] || fail "$scene: no color file for ref1"
    PYTHONPATH=$(dirname -- "$0") python3 - "$dir/self.png" "$(dirname -- "$scene")/$color" <<'PY' || fail "--from-ref ref1 point self-view: not ref1's pixels"
import sys
from read_png import read_png

w, h, ch, out = read_png(sys.argv[1])
rw, rh, rch, ref = read_png(sys.argv[2])
assert (w, h) == (rw, rh) and ch == 4 and rch >= 3, (w, h, ch, rw, rh, rch)
covered = bad = 0
for y in range(h):
    for x in range(w):
        px = out[y][4 * x : 4 * x + 4]
        if px[3] != 255: continue
        covered += 1
        bad += px[:3] != ref[y][rch * x : rch * x + 3]
print(covered, bad, file=sys.stderr)
sys.exit(0 if bad == 0 and covered > w * h // 2 else 1)
PY
    ;;
  economy_disable)
    render -o "$dir/all.png" --stats
    all_loaded=$(stat components_loaded) all_warped=$(stat pixels_warped)
    render -o "$dir/one.png" --stats --disable ref1
    one_loaded=$(stat components_loaded) one_warped=$(stat pixels_warped)
    [[ $one_loaded -eq $((all_loaded - 1)) ]] ||
      fail "--disable ref1: components_loaded $one_loaded, expected $((all_loaded - 1))"
    [[ $one_warped -lt $all_warped ]] || fail "--disable ref1: pixels_warped $one_warped, not < $all_warped"
    render -o "$dir/none.png" --stats --disable ref0,ref1
    [[ $(stat components_loaded) -eq 0 && $(stat pixels_warped) -eq 0 ]] ||
      fail "--disable ref0,ref1: $(<"$scratch/stderr")"
    ;;
  economy_unread)
    mkdir -p -- "$dir/scene"
    cp -- synth/dining/* "$dir/scene/"
    rm -- "$dir/scene/ref1.png" "$dir/scene/ref1_depth.exr" "$dir/scene/ref1_object.exr"
    run_capture "$scratch" "$ibr_render" -s "$dir/scene/scene.json" --camera "$cam" --disable ref1 \
      -o "$dir/out.png" --stats
    expect_rc 0 "$scratch" "--disable ref1 with ref1's files deleted"
    [[ $(stat components_loaded) -eq 1 ]] || fail "components_loaded $(stat components_loaded), expected 1"
    expect_png "$dir/out.png" 160 120
    ;;
  economy_aov)
    render -o "$dir/plain.exr" --stats
    [[ $(stat aov_readbacks) -eq 0 ]] || fail "no --aov: aov_readbacks $(stat aov_readbacks), expected 0"
    render -o "$dir/plain.png" --stats --mode line
    [[ $(stat aov_readbacks) -eq 0 ]] || fail "line, no --aov: aov_readbacks $(stat aov_readbacks), expected 0"
    render -o "$dir/z.exr" --stats --aov Z
    [[ $(stat aov_readbacks) -gt 0 ]] || fail "--aov Z: aov_readbacks 0"
    render -o "$dir/ids.exr" --stats --aov component
    [[ $(stat aov_readbacks) -gt 0 ]] || fail "--aov component: aov_readbacks 0"
    ;;
  economy_point)
    render -o "$dir/point.png" --stats --mode point
    for key in triangles_built triangles_drawn triangles_skin triangles_culled quads_merged; do
      [[ $(stat $key) -eq 0 ]] || fail "point mode: $key $(stat $key), expected 0"
    done
    [[ $(stat points_drawn) -gt 0 ]] || fail "point mode: points_drawn 0"
    [[ $(stat points_drawn) -eq $(stat pixels_warped) ]] ||
      fail "point mode: points_drawn $(stat points_drawn) != pixels_warped $(stat pixels_warped)"
    render -o "$dir/triangle.png" --stats --mode triangle
    [[ $(stat triangles_built) -gt 0 ]] || fail "triangle mode: triangles_built 0"
    [[ $(stat quads_merged) -gt 0 ]] || fail "triangle mode: quads_merged 0 (the room's walls are planar)"
    render -o "$dir/line.png" --stats --mode line
    [[ $(stat quads_merged) -eq 0 ]] || fail "line mode: quads_merged $(stat quads_merged), expected 0"
    ;;
  deterministic)
    format=$1 mode=$2
    extra=()
    [[ $format == exr ]] && extra=(--aov "$all_aovs")
    render --mode "$mode" -o "$dir/a.$format" "${extra[@]}"
    [[ $format == exr ]] && wait_next_second
    render --mode "$mode" -o "$dir/b.$format" "${extra[@]}"
    if [[ $format == exr ]]; then
      exr_mask_date "$dir/a.exr" "$dir/a.masked"
      exr_mask_date "$dir/b.exr" "$dir/b.masked"
      cmp -- "$dir/a.masked" "$dir/b.masked" >&2 || fail "$mode: two runs gave different EXR pixels or header"
    fi
    cmp -- "$dir/a.$format" "$dir/b.$format" >&2 ||
      fail "$mode: two runs gave different .$format bytes$([[ $format == exr ]] && echo ' (only the capDate time stamp differs)')"
    ;;
  cache)
    # --cache DIR: the first render stores the topologies and covers there (cache_loads 0), a
    # second process reads them (cache_loads > 0); both give the bytes of a render without.
    render -o "$dir/plain.png"
    render -o "$dir/first.png" --cache "$dir/cache" --stats
    [[ $(stat cache_loads) -eq 0 ]] || fail "the first render read $(stat cache_loads) from the cache"
    [[ -n $(ls -- "$dir/cache") ]] || fail "--cache: nothing stored in $dir/cache"
    render -o "$dir/second.png" --cache "$dir/cache" --stats
    [[ $(stat cache_loads) -gt 0 ]] || fail "the second render read nothing from the cache"
    cmp -- "$dir/first.png" "$dir/plain.png" >&2 || fail "--cache (storing) changed the image"
    cmp -- "$dir/second.png" "$dir/plain.png" >&2 || fail "--cache (reading) changed the image"
    # A command that fails makes no cache folder.
    run_capture "$scratch" "$ibr_render" -s "$dir/no-such-scene.json" -o "$dir/x.png" \
      --cache "$dir/never"
    expect_rc 1 "$scratch" "ibr-render of a missing scene"
    [[ ! -e $dir/never ]] || fail "a failed ibr-render made its --cache folder"
    ;;
  threads)
    mode=$1
    # LP_NUM_THREADS=1; --threads 1 (one thread in all: both halves on one GL context);
    # --threads 3; the default.
    for n in 1 t1 t3 default; do
      if [[ $n == 1 ]]; then
        export LP_NUM_THREADS=1
      else
        unset LP_NUM_THREADS
      fi
      extra=()
      [[ $n == t* ]] && extra=(--threads "${n#t}")
      render --mode "$mode" -o "$dir/$n.png" "${extra[@]}"
      render --mode "$mode" -o "$dir/$n.exr" --aov "$all_aovs" "${extra[@]}"
      exr_mask_date "$dir/$n.exr" "$dir/$n.masked"
    done
    for n in 1 t1 t3; do
      what=$([[ $n == 1 ]] && echo LP_NUM_THREADS=1 || echo "--threads ${n#t}")
      cmp -- "$dir/$n.png" "$dir/default.png" >&2 || fail "$mode: $what and the default differ (PNG)"
      cmp -- "$dir/$n.masked" "$dir/default.masked" >&2 ||
        fail "$mode: $what and the default differ (EXR with AOVs)"
    done
    ;;
  far_camera)
    for e in 1e20 1e39 1e308 -1e308; do
      printf '{"eyep": [%s, 1.5, 2], "P": [[0.0125, 0, -0.5], [0, -0.0125, 0.375], [0, 0, -1]], "width": 80, "height": 60}\n' \
        "$e" >"$dir/far.json"
      for mode in point line triangle; do
        cam=$dir/far.json render --mode "$mode" -o "$dir/far-$mode.png"
        expect_png "$dir/far-$mode.png" 80 60
      done
    done
    ;;
  keeps_output)
    for f in out.png out.exr; do printf 'precious\n' >"$dir/$f"; done
    # fails CODE ARGS...: ibr-render -s SCENE ARGS... exits with CODE.
    fails() {
      local code=$1
      shift
      run_capture "$scratch" "$ibr_render" -s "$scene" "$@"
      expect_rc "$code" "$scratch" "ibr-render $*"
    }
    fails 1 --camera "$cam" --disable ref9 -o "$dir/out.png"
    fails 1 --camera "$cam" --magnify 999,999 -o "$dir/out.png"
    fails 1 --camera synth/cam/width_zero.json -o "$dir/out.png"
    fails 1 --camera synth/cam/nope.json -o "$dir/out.exr"
    fails 2 --camera "$cam" --aov depth -o "$dir/out.exr"
    fails 2 --camera "$cam" --mode quad -o "$dir/out.png"
    for f in out.png out.exr; do
      [[ $(<"$dir/$f") == precious ]] || fail "$dir/$f was modified by a failed render"
    done
    no_temp_files "$dir"
    [[ $(find "$dir" -mindepth 1 | wc -l) -eq 2 ]] || fail "files appeared in $dir: $(ls -A "$dir")"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: ibr-render $case $*"
