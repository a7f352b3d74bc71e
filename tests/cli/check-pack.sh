#!/usr/bin/env bash
# check-pack.sh BIN_DIR CASE   (run in the fixture folder; BIN_DIR holds the ibr tools)
#
# ibr-scene --pack on an ibr-synth dining scene of 3 views of 160x120 (written by the case):
#   render   the packed scene renders byte-identical (cmp) to its source in point, line and
#            triangle modes, PNG and EXR with the Z, component and source AOVs; the source's
#            files keep their bytes; the pack is scene.json + refK.exr, no temporary left;
#            packing twice gives the same bytes; the one-line summary
#   cut      ibr-cut --box on the packed scene gives a state that renders byte-identical to the
#            source's cut, and whose layers and clipboard are the same bytes (the state without
#            its "scenes" member); ibr-info -s, --json (the same extents) and --sheet (the same
#            contact and mask sheets) work on the packed scene; ibr-import
#            of the packed scene's state into the source's; ibr-scene --check
#   oiiotool `oiiotool --info -v` reads a packed file's three parts ("skipped: oiiotool not
#            installed" otherwise)
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-pack.sh BIN_DIR render|cut|oiiotool" >&2; exit 2; }
bin=$1
case=$2
dir=out/pack-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch


run_ok "ibr-synth" "$bin/ibr-synth" dining -o "$dir/src" --views 3 --size 160x120 -q
src=$dir/src/scene.json
md5sum "$dir"/src/* >"$dir/src.md5"
run_ok "ibr-scene --pack" "$bin/ibr-scene" --pack "$src" -o "$dir/packed"
[[ $(<"$scratch/stderr") =~ ^ibr-scene:\ wrote\ $dir/packed\ \(3\ components,\ [0-9.]+\ MB\)$ ]] ||
  { show "$scratch" >&2; fail "ibr-scene --pack: unexpected summary"; }
packed=$dir/packed/scene.json
md5sum -c --quiet "$dir/src.md5" || fail "packing changed the source's files"
[[ $(cd "$dir/packed" && ls -A | tr '\n' ' ') == "ref0.exr ref1.exr ref2.exr scene.json " ]] ||
  fail "unexpected pack contents: $(ls -A "$dir/packed")"
no_temp_files "$dir"
grep -q '"packed": "ref1.exr"' "$packed" || fail "the manifest names no packed file"
grep -q '"packed_identity": "[0-9]*:[0-9a-f]\{16\}"' "$packed" || fail "no packed_identity"
! grep -q '"color"\|"depth"\|"depth_channel"' "$packed" || fail "the packed manifest names files"

case $case in
  render)
    mkdir -p "$dir/empty"
    run_ok "ibr-scene --pack into an empty folder" "$bin/ibr-scene" --pack "$src" -o "$dir/empty" -q
    for f in scene.json ref0.exr ref2.exr; do
      cmp -s "$dir/packed/$f" "$dir/empty/$f" || fail "packing twice: $f differs"
    done
    for mode in point line triangle; do
      for out in png exr; do
        aov=()
        [[ $out == exr ]] && aov=(--aov Z,component,source)
        run_ok "ibr-render source $mode $out" "$bin/ibr-render" -s "$src" --mode "$mode" \
          -o "$dir/a_$mode.$out" "${aov[@]}"
        run_ok "ibr-render packed $mode $out" "$bin/ibr-render" -s "$packed" --mode "$mode" \
          -o "$dir/b_$mode.$out" "${aov[@]}"
        cmp -s "$dir/a_$mode.$out" "$dir/b_$mode.$out" ||
          fail "$mode $out: the packed scene's render differs from the source's"
      done
    done
    ;;
  cut)
    run_ok "ibr-cut source" "$bin/ibr-cut" -s "$src" --box 40,40,100,90 -o "$dir/a.json"
    run_ok "ibr-cut packed" "$bin/ibr-cut" -s "$packed" --box 40,40,100,90 -o "$dir/b.json"
    # The states but their "scenes" member (the scene's path and fingerprint).
    strip() { sed '/^  "scenes": \[$/,/^  \],\{0,1\}$/d' "$1"; }
    grep -q '"clipboard"' "$dir/b.json" || fail "the packed cut has no clipboard"
    ! cmp -s "$dir/a.json" "$dir/b.json" || fail "the states name the same scene"
    [[ $(strip "$dir/a.json") == "$(strip "$dir/b.json")" ]] ||
      fail "the packed scene's cut state differs from the source's (but for its scene)"
    for m in point triangle; do
      run_ok "ibr-render -i source cut" "$bin/ibr-render" -s "$src" -i "$dir/a.json" --mode "$m" \
        -o "$dir/a_cut_$m.png"
      run_ok "ibr-render -i packed cut" "$bin/ibr-render" -s "$packed" -i "$dir/b.json" --mode "$m" \
        -o "$dir/b_cut_$m.png"
      cmp -s "$dir/a_cut_$m.png" "$dir/b_cut_$m.png" || fail "$m: the cut states render differently"
    done
    "$bin/ibr-info" -s "$packed" >"$dir/info.txt" 2>/dev/null || fail "ibr-info -s packed failed"
    grep -q '^  1 ref1  160x120  depth .* ref1.exr + ref1.exr$' "$dir/info.txt" ||
      fail "ibr-info: unexpected summary: $(cat "$dir/info.txt")"
    # --json: the extents (every pixel read) equal the source's.
    extent() { sed -n '/^  "extent": {$/,/^  },\{0,1\}$/p' "$1"; }
    "$bin/ibr-info" -s "$src" --json >"$dir/info_a.json" || fail "ibr-info --json source"
    "$bin/ibr-info" -s "$packed" --json >"$dir/info_b.json" || fail "ibr-info --json packed"
    [[ $(extent "$dir/info_a.json" | wc -l) -gt 10 ]] || fail "ibr-info --json: no extent"
    [[ $(extent "$dir/info_a.json") == "$(extent "$dir/info_b.json")" ]] ||
      fail "ibr-info --json: the packed scene's extents differ"
    "$bin/ibr-info" -s "$packed" --sheet "$dir/sheet_b.png" >/dev/null 2>&1 || fail "ibr-info --sheet packed"
    "$bin/ibr-info" -s "$src" --sheet "$dir/sheet_a.png" >/dev/null 2>&1 || fail "ibr-info --sheet source"
    cmp -s "$dir/sheet_a.png" "$dir/sheet_b.png" || fail "the contact sheets differ"
    "$bin/ibr-info" -s "$packed" -i "$dir/b.json" --sheet "$dir/msheet_b.png" >/dev/null 2>&1 ||
      fail "ibr-info -i --sheet packed"
    "$bin/ibr-info" -s "$src" -i "$dir/a.json" --sheet "$dir/msheet_a.png" >/dev/null 2>&1 ||
      fail "ibr-info -i --sheet source"
    cmp -s "$dir/msheet_a.png" "$dir/msheet_b.png" || fail "the mask sheets differ"
    "$bin/ibr-scene" --check "$packed" >"$dir/check_b.txt" || fail "ibr-scene --check packed"
    "$bin/ibr-scene" --check "$src" >"$dir/check_a.txt" || fail "ibr-scene --check source"
    cmp -s "$dir/check_a.txt" "$dir/check_b.txt" || fail "--check lines differ"
    run_ok "ibr-import of the packed scene's state" "$bin/ibr-import" -s "$src" -i "$dir/a.json" \
      --from "$packed" --from-state "$dir/b.json" -o "$dir/imported.json"
    grep -q 'packed/scene.json' "$dir/imported.json" || fail "the import does not name the packed scene"
    run_ok "ibr-render -i imported" "$bin/ibr-render" -s "$src" -i "$dir/imported.json" \
      -o "$dir/imported.png"
    ;;
  oiiotool)
    if ! command -v oiiotool >/dev/null 2>&1; then
      echo "skipped: oiiotool not installed"
      exit 77
    fi
    oiiotool --info -v "$dir/packed/ref0.exr" >"$dir/oiio.txt" 2>&1 || fail "oiiotool --info failed: $(cat "$dir/oiio.txt")"
    grep -q '160 x  *120, 4 channel, float openexr' "$dir/oiio.txt" ||
      fail "oiiotool: no 160x120 float image part: $(cat "$dir/oiio.txt")"
    # image 160x120 (R, G, B, Z), proxy 20x15 (D), bounds 5x4 (Dmin, Dmax)
    grep -q '3 subimages: 160x120 \[f,f,f,f\], 20x15 \[f\], 5x4 \[f,f\]' "$dir/oiio.txt" ||
      fail "oiiotool: not the three parts: $(cat "$dir/oiio.txt")"
    grep -q 'channel list: R, G, B, Z' "$dir/oiio.txt" || fail "oiiotool: not R, G, B, Z"
    grep -q 'tile size: 32 x 32' "$dir/oiio.txt" || fail "oiiotool: not 32x32 tiles"
    grep -q 'compression: "none"' "$dir/oiio.txt" || fail "oiiotool: compressed"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: pack $case"
