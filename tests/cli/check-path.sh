#!/usr/bin/env bash
# check-path.sh BIN_DIR CASE   (run in the fixture folder; BIN_DIR holds the ibr tools)
#
# ibr-render --path on ibr-synth's dining room (3 views of 64x48), an 8-frame orbit that
# ibr-view path writes:
#   shards     one run writes frames 00000..00007; --shard I/4 for I = 1..4 write the same
#              bytes, each its own block of 2 (and in triangle mode, --shard I/2 with
#              --threads 1 those of a default run); ibr-info --sheet --frames of them is a 3 x 3
#              sheet, as are --frames 'f_%05d.png' and the quoted glob 'f_*.png' (and a
#              pattern that matches nothing is an error); --width 32 alone renders every
#              frame at 32x24 (the aspect kept); --frames 2-5 writes those 4 only; a frame of the path is the render of
#              its camera by ibr-render --camera; -q prints nothing
#   resume     after deleting two frames, --skip-existing renders those two only (--stats:
#              frames 2, skipped 6) and leaves the others' files untouched (same inode and
#              time); no temporary file is left
#   progress   --progress json prints one JSON line per frame: frame, of, ms, file; without
#              it, one line per frame (not a terminal)
#   nerfstudio a camera_path.json as nerfstudio's viewer writes it (keyframes, extra keys,
#              fov, aspect) renders at its render_width x render_height
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-path.sh BIN_DIR shards|resume|progress|nerfstudio" >&2; exit 2; }
bin=$1
case=$2
dir=out/path-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

run_ok "ibr-synth" "$bin/ibr-synth" dining -o "$dir/src" --views 3 --size 64x48 -q
src=$dir/src/scene.json
run_ok "ibr-view path orbit" "$bin/ibr-view" -s "$src" -o "$dir/orbit.json" path orbit --frames 8

frames_of() { (cd -- "$1" && ls) | tr '\n' ' '; }

case $case in
  shards)
    mkdir -p "$dir/one" "$dir/four" "$dir/part"
    run_ok "ibr-render --path" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
      -o "$dir/one/f_%05d.png" --mode point -q
    [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "-q printed on stderr"; }
    [[ $(frames_of "$dir/one") == "f_00000.png f_00001.png f_00002.png f_00003.png f_00004.png f_00005.png f_00006.png f_00007.png " ]] ||
      fail "one run wrote: $(frames_of "$dir/one")"
    for i in 1 2 3 4; do
      run_ok "--shard $i/4" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
        -o "$dir/four/f_%05d.png" --mode point --shard "$i/4" -q
      [[ $(ls -- "$dir/four" | wc -l) -eq $((2 * i)) ]] || fail "--shard $i/4 did not write its 2 frames"
    done
    diff -r -- "$dir/one" "$dir/four" >/dev/null || fail "4 shards differ from one run"
    # In triangle mode, 2 shards of one thread each (--threads 1: both halves of a frame on
    # one GL context, llvmpipe rasterizing on it) give one default run's bytes.
    mkdir -p "$dir/tri_one" "$dir/tri_two"
    run_ok "ibr-render --path, triangle mode" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
      -o "$dir/tri_one/f_%05d.png" -q
    for i in 1 2; do
      run_ok "--shard $i/2 --threads 1" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
        -o "$dir/tri_two/f_%05d.png" --shard "$i/2" --threads 1 -q
    done
    diff -r -- "$dir/tri_one" "$dir/tri_two" >/dev/null ||
      fail "triangle mode: 2 shards with --threads 1 differ from one default run"
    # A sheet of the frames: 3 x 3 cells of 32 px with 4 px gaps.
    run_ok "ibr-info --sheet --frames" "$bin/ibr-info" --sheet "$dir/sheet.png" --thumb 32 \
      --frames "$dir"/one/f_*.png
    [[ $(png_info "$dir/sheet.png") == "112 112 8 2" ]] || fail "the frames' sheet: $(png_info "$dir/sheet.png")"
    for pattern in "$dir/one/f_%05d.png" "$dir/one/f_*.png"; do
      run_ok "ibr-info --frames $pattern" "$bin/ibr-info" --sheet "$dir/sheet2.png" --thumb 32 \
        --frames "$pattern"
      cmp -s "$dir/sheet.png" "$dir/sheet2.png" || fail "--frames '$pattern' made another sheet"
    done
    run_capture "$scratch" "$bin/ibr-info" --sheet "$dir/sheet3.png" --frames "$dir/one/g_*.png"
    expect_rc 1 "$scratch" "--frames matching nothing"
    grep -q 'g_\*\.png: no file matches' "$scratch/stderr" || { show "$scratch" >&2; fail "--frames g_*.png: message"; }
    mkdir -p "$dir/narrow"
    run_ok "--width 32 alone" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
      -o "$dir/narrow/f_%05d.png" --mode point --frames 0-1 --width 32 -q
    [[ $(png_info "$dir/narrow/f_00001.png") == "32 24 8 6" ]] ||
      fail "--width 32 alone: $(png_info "$dir/narrow/f_00001.png"), expected 32x24"
    run_ok "--frames 2-5" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
      -o "$dir/part/f_%05d.png" --mode point --frames 2-5 -q
    [[ $(frames_of "$dir/part") == "f_00002.png f_00003.png f_00004.png f_00005.png " ]] ||
      fail "--frames 2-5 wrote: $(frames_of "$dir/part")"
    # Frame 3 is the render of its camera alone.
    python3 - "$dir/orbit.json" "$dir/cam3.json" <<'PY' || fail "could not write frame 3's camera"
import json, math, sys
d = json.load(open(sys.argv[1]))
f = d["camera_path"][3]
m = f["camera_to_world"]
w, h = d["render_width"], d["render_height"]
fy = 0.5 * h / math.tan(math.radians(f["fov"]) / 2)
rows = [m[0:4], m[4:8], m[8:12], m[12:16]]
json.dump({"pinhole": {"fx": fy, "fy": fy, "cx": w / 2, "cy": h / 2, "world_from_camera": rows,
           "axes": "opengl"}, "width": w, "height": h}, open(sys.argv[2], "w"))
PY
    run_ok "ibr-render --camera" "$bin/ibr-render" -s "$src" --camera "$dir/cam3.json" \
      --mode point -o "$dir/cam3.png"
    cmp -s -- "$dir/cam3.png" "$dir/one/f_00003.png" ||
      fail "frame 3 of the path is not the render of its camera"
    ;;
  resume)
    mkdir -p "$dir/f"
    run_ok "ibr-render --path" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
      -o "$dir/f/f_%05d.png" --mode point -q
    before=$(stat -c '%i %Y' -- "$dir/f/f_00000.png")
    rm -- "$dir/f/f_00002.png" "$dir/f/f_00006.png"
    sleep 1
    run_ok "--skip-existing" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
      -o "$dir/f/f_%05d.png" --mode point --skip-existing --stats
    grep -q '"frames":2' "$scratch/stderr" && grep -q '"skipped":6' "$scratch/stderr" ||
      { show "$scratch" >&2; fail "--skip-existing: not 2 frames rendered and 6 skipped"; }
    [[ -f $dir/f/f_00002.png && -f $dir/f/f_00006.png ]] || fail "the deleted frames were not rendered"
    [[ $(stat -c '%i %Y' -- "$dir/f/f_00000.png") == "$before" ]] || fail "an existing frame was written again"
    no_temp_files "$dir/f"
    ;;
  progress)
    mkdir -p "$dir/f"
    run_ok "--progress json" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
      -o "$dir/f/f_%05d.png" --mode point --progress json
    [[ $(grep -cE '^\{"file":"[^"]*f_0000[0-7]\.png","frame":[0-7],"ms":[0-9.e+-]+,"of":8\}$' "$scratch/stderr") -eq 8 ]] ||
      { show "$scratch" >&2; fail "--progress json: not 8 JSON lines"; }
    run_ok "progress lines" "$bin/ibr-render" -s "$src" --path "$dir/orbit.json" \
      -o "$dir/f/f_%05d.png" --mode point
    [[ $(grep -c '^ibr-render: frame [1-8]/8 ' "$scratch/stderr") -eq 8 ]] ||
      { show "$scratch" >&2; fail "not one progress line per frame"; }
    ;;
  nerfstudio)
    cat >"$dir/ns.json" <<'JSON'
{"keyframes": [], "camera_type": "perspective", "render_height": 30, "render_width": 40,
 "camera_path": [
  {"camera_to_world": [1, 0, 0, 0, 0, 1, 0, 1.75, 0, 0, 1, 1.85, 0, 0, 0, 1], "fov": 50, "aspect": 1.3333},
  {"camera_to_world": [1, 0, 0, 0.2, 0, 1, 0, 1.75, 0, 0, 1, 1.85, 0, 0, 0, 1], "fov": 50, "aspect": 1.3333}],
 "fps": 24, "seconds": 2, "smoothness_value": 0.5, "is_cycle": false, "crop": null}
JSON
    mkdir -p "$dir/f"
    run_ok "ibr-render --path (nerfstudio's)" "$bin/ibr-render" -s "$src" --path "$dir/ns.json" \
      -o "$dir/f/%d.png" --mode point -q
    [[ $(png_info "$dir/f/0.png") == "40 30 8 6" && $(png_info "$dir/f/1.png") == "40 30 8 6" ]] ||
      fail "not two 40x30 frames: $(frames_of "$dir/f")"
    cmp -s -- "$dir/f/0.png" "$dir/f/1.png" && fail "two different cameras gave the same frame"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok"
