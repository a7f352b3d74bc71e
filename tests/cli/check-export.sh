#!/usr/bin/env bash
# check-export.sh BIN_DIR TESTBIN_DIR CASE   (run in the fixture folder; BIN_DIR holds the ibr
# tools, TESTBIN_DIR image-psnr)
#
# ibr-export on an ibr-synth dining scene of 6 views of 96x72 with a box cut (written by the
# case):
#   nerfstudio  the folder holds transforms.json (camera_model, depth_unit_scale_factor, per
#               frame paths and intrinsics) and one 8-bit RGB image, 16-bit depth and 8-bit
#               mask PNG per reference, no temporary left; one progress line per frame, none
#               with -q; --stats counts 6 frames; ibr-scene --from-transforms reads it back and
#               ibr-render of that scene from ref0 with ref0 alone equals the exported frame
#               (idiff, "skipped: idiff not installed" otherwise); --progress json prints a
#               JSON line per frame (frame, of, ms, file); an export of the same input
#               gives the same bytes; --force replaces it; --depth exr writes EXR depth; a
#               disabled reference keeps its frame and camera; --cameras FILE FILE writes a
#               frame per file named by its stem, and --ply adds sparse_pc.ply (the points
#               --stats counts) as ply_file_path
#   ply         binary little-endian header, the vertex count --stats reports, the file size
#               that count gives, the same bytes twice, --normals adds nx ny nz,
#               --linear-colors adds red_linear green_linear blue_linear after red green
#               blue (open3d reads colors and normals), --voxel
#               merges to fewer points; open3d reads the same count ("skipped:
#               python3-open3d not installed" otherwise)
#   colmap      images/, sparse/0/{cameras,images,points3D}.txt (one PINHOLE camera for the six
#               references of one size, six images with world-to-camera poses, the points
#               --stats counts, each with a track of at least one observation whose 2D point
#               exists) and stereo/depth_maps/NAME.png.geometric.bin (header 96&72&1& and
#               96x72 floats); ibr-scene --from-colmap reads it back and its render from ref0
#               with ref0 alone is within 40 dB of the exported frame; colmap model_analyzer
#               reads the model with 6 images and the same point count, and model_converter
#               converts it to binary ("skipped: colmap not installed" otherwise)
#   scene       the dining scene cut, painted, a copy pasted, moved and turned (each edit
#               changes the render); --format scene
#               writes scene.json with one component per drawn item; ibr-render of it (every
#               reference) is within 45 dB of ibr-render of the state (undimmed) from ref0 and
#               ref3, in point and triangle mode; the same bytes twice
#   progress    on a terminal (script(1)) a progress bar redrawn with carriage returns that
#               ends "6/6 frames in"; -q prints nothing there either
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 3 ]] || {
  echo "usage: check-export.sh BIN_DIR TESTBIN_DIR nerfstudio|ply|colmap|scene|progress" >&2
  exit 2
}
bin=$1
testbin=$2
case=$3
skipped=0
dir=out/export-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

run_ok "ibr-synth" "$bin/ibr-synth" dining -o "$dir/src" --views 6 --size 96x72 -q
src=$dir/src/scene.json
run_ok "ibr-cut" "$bin/ibr-cut" -s "$src" --box 30,30,60,50 -o "$dir/cut.json"

# psnr_at_least DB A B WHAT: fails unless image-psnr A B is DB or more.
psnr_at_least() {
  local db
  db=$("$testbin/image-psnr" "$2" "$3") || fail "$4: image-psnr failed"
  [[ $db == inf ]] || awk -v d="$db" -v min="$1" 'BEGIN { exit !(d >= min) }' ||
    fail "$4: PSNR $db dB, expected at least $1 dB"
  echo "$4: PSNR $db dB"
}

if [[ $case == nerfstudio ]]; then
  ns=$dir/ns
  run_ok "ibr-export" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" --format nerfstudio \
    -o "$ns" --stats
  [[ $(grep -c '^ibr-export: frame [1-6]/6 ref[0-5]$' "$scratch/stderr") -eq 6 ]] ||
    { show "$scratch" >&2; fail "expected 6 progress lines"; }
  grep -q '^{.*"frames":6' "$scratch/stderr" || { show "$scratch" >&2; fail "--stats: no frames"; }
  no_temp_files "$dir"
  t=$ns/transforms.json
  for key in '"camera_model": "OPENCV"' '"depth_unit_scale_factor": 0.001' \
    '"file_path": "images/ref3.png"' '"depth_file_path": "depth/ref3.png"' \
    '"mask_path": "masks/ref3.png"' '"transform_matrix"' '"fl_x"' '"cx"' '"w": 96' '"h": 72'; do
    grep -qF -- "$key" "$t" || fail "transforms.json lacks $key"
  done
  for k in 0 1 2 3 4 5; do
    [[ $(png_info "$ns/images/ref$k.png") == "96 72 8 2" ]] || fail "images/ref$k.png: not 8-bit RGB"
    [[ $(png_info "$ns/depth/ref$k.png") == "96 72 16 0" ]] || fail "depth/ref$k.png: not 16-bit gray"
    [[ $(png_info "$ns/masks/ref$k.png") == "96 72 8 0" ]] || fail "masks/ref$k.png: not 8-bit gray"
  done
  run_ok "ibr-export --progress json" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" \
    --format nerfstudio -o "$dir/nsjson" --progress json
  [[ $(grep -cE '^\{"file":"images/ref[0-5]\.png","frame":[0-5],"ms":[0-9.e+-]+,"of":6\}$' "$scratch/stderr") -eq 6 ]] ||
    { show "$scratch" >&2; fail "--progress json: not 6 JSON lines"; }
  run_ok "ibr-export -q" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" --format nerfstudio \
    -o "$dir/ns2" -q
  [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "-q printed on stderr"; }
  diff -r -- "$ns" "$dir/ns2" >/dev/null || fail "two exports of the same input differ"
  run_ok "ibr-export --force" "$bin/ibr-export" -s "$src" --format nerfstudio -o "$dir/ns2" \
    --force -q
  cmp -s -- "$ns/images/ref0.png" "$dir/ns2/images/ref0.png" &&
    fail "--force did not replace the export (the cut is still in it)"
  run_ok "ibr-export --depth exr" "$bin/ibr-export" -s "$src" --format nerfstudio \
    -o "$dir/nsexr" --depth exr -q
  grep -qF '"depth_file_path": "depth/ref0.exr"' "$dir/nsexr/transforms.json" ||
    fail "--depth exr: no EXR depth path"
  exr_channels "$dir/nsexr/depth/ref0.exr" >/dev/null || fail "--depth exr: not an EXR"
  # A disabled reference (never read) still has its frame, with its camera.
  sed 's/"disabled": \[\]/"disabled": ["ref2"]/' "$dir/cut.json" >"$dir/disabled.json"
  grep -qF '"ref2"' "$dir/disabled.json" || fail "could not disable ref2"
  run_ok "ibr-export, ref2 disabled" "$bin/ibr-export" -s "$src" -i "$dir/disabled.json" \
    --format nerfstudio -o "$dir/nsdis" -q
  cmp -s -- "$t" "$dir/nsdis/transforms.json" ||
    fail "the disabled reference's frame has another camera"
  # Camera files: one frame each, named by the file's stem; --ply adds the drawn points.
  run_ok "ibr-view export" "$bin/ibr-view" -s "$src" -o "$dir/side.json" export
  cp -- "$dir/side.json" "$dir/front.json"
  run_ok "ibr-export --cameras FILE FILE --ply" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" \
    --format nerfstudio --cameras "$dir/side.json" "$dir/front.json" --ply --voxel 0.05 \
    -o "$dir/nsfiles" --stats
  grep -q '"frames":2' "$scratch/stderr" || { show "$scratch" >&2; fail "--cameras FILE FILE: not 2 frames"; }
  np=$(sed -nE 's/.*"points":([0-9]+).*/\1/p' "$scratch/stderr")
  for key in '"file_path": "images/side.png"' '"file_path": "images/front.png"' \
    '"ply_file_path": "sparse_pc.ply"'; do
    grep -qF -- "$key" "$dir/nsfiles/transforms.json" || fail "--cameras/--ply: transforms.json lacks $key"
  done
  grep -qa "^element vertex $np\$" "$dir/nsfiles/sparse_pc.ply" ||
    fail "sparse_pc.ply: not the $np points --stats reports"
  cmp -s -- "$dir/nsfiles/images/side.png" "$dir/nsfiles/images/front.png" ||
    fail "two frames from the same camera differ"
  run_ok "ibr-scene --from-transforms" "$bin/ibr-scene" --from-transforms "$t" \
    -o "$dir/again.json"
  run_ok "ibr-render" "$bin/ibr-render" -s "$dir/again.json" --from-ref ref0 --references ref0 \
    --mode point --no-fill -o "$dir/again-ref0.png"
  if command -v idiff >/dev/null && command -v oiiotool >/dev/null; then
    oiiotool "$dir/again-ref0.png" --ch R,G,B -o "$dir/again-ref0-rgb.png" ||
      fail "oiiotool failed"
    idiff -q "$dir/again-ref0-rgb.png" "$ns/images/ref0.png" >/dev/null ||
      fail "the re-imported scene's render from ref0 differs from the exported frame"
  else
    echo "skipped: idiff not installed"
    skipped=1
  fi
elif [[ $case == colmap ]]; then
  col=$dir/colmap
  run_ok "ibr-export colmap" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" --format colmap \
    -o "$col" --stats -q
  n=$(sed -nE 's/.*"points":([0-9]+).*/\1/p' "$scratch/stderr")
  grep -q '"frames":6' "$scratch/stderr" || { show "$scratch" >&2; fail "--stats: not 6 frames"; }
  [[ -n $n && $n -gt 100 ]] || { show "$scratch" >&2; fail "--stats: $n points"; }
  no_temp_files "$dir"
  sp=$col/sparse/0
  [[ $(grep -vc '^#' "$sp/cameras.txt") -eq 1 ]] || fail "cameras.txt: not one camera"
  grep -qE '^1 PINHOLE 96 72 [0-9.e+-]+ [0-9.e+-]+ [0-9.e+-]+ [0-9.e+-]+$' "$sp/cameras.txt" ||
    fail "cameras.txt: no PINHOLE 96x72 camera: $(cat "$sp/cameras.txt")"
  [[ $(grep -cE '^[1-6]( [-0-9.e+]+){7} 1 ref[0-5]\.png$' "$sp/images.txt") -eq 6 ]] ||
    fail "images.txt: not six image lines"
  [[ $(grep -vc '^#' "$sp/points3D.txt") -eq $n ]] || fail "points3D.txt: not $n points"
  # Every track entry names an image line and a 2D point of that image that names the point back.
  awk 'FNR == 1 { file++ }
    file == 1 && !/^#/ { rec++; if (rec % 2 == 1) { id = $1 } else { for (k = 3; k <= NF; k += 3) pt[id, (k / 3) - 1] = $k } }
    file == 2 && !/^#/ { if (NF < 10) { print "point " $1 ": no track"; bad = 1 }
      for (k = 9; k < NF; k += 2) if (pt[$k, $(k + 1)] != $1) { print "point " $1 ": track " $k "," $(k + 1) " does not name it"; bad = 1 } }
    END { exit bad }' "$sp/images.txt" "$sp/points3D.txt" || fail "points3D.txt tracks are inconsistent"
  bin0=$col/stereo/depth_maps/ref0.png.geometric.bin
  [[ $(head -c 9 -- "$bin0") == "96&72&1&"* ]] || fail "depth map header: $(head -c 12 -- "$bin0")"
  [[ $(stat -c %s -- "$bin0") -eq $((8 + 96 * 72 * 4)) ]] || fail "depth map size"
  [[ $(png_info "$col/images/ref0.png") == "96 72 8 2" ]] || fail "images/ref0.png: not 8-bit RGB"
  run_ok "ibr-scene --from-colmap" "$bin/ibr-scene" --from-colmap "$sp" \
    --depth-dir "$col/stereo/depth_maps" -o "$dir/colmap-again.json"
  run_ok "ibr-render" "$bin/ibr-render" -s "$dir/colmap-again.json" --from-ref ref0 \
    --references ref0 --mode point --no-fill -o "$dir/colmap-ref0.png"
  psnr_at_least 40 "$dir/colmap-ref0.png" "$col/images/ref0.png" "colmap round trip, ref0"
  run_ok "ibr-export colmap again" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" \
    --format colmap -o "$dir/colmap2" -q
  diff -r -- "$col" "$dir/colmap2" >/dev/null || fail "two exports of the same input differ"
  if command -v colmap >/dev/null; then
    QT_QPA_PLATFORM=offscreen colmap model_analyzer --path "$sp" >"$scratch/analyzer" 2>&1 ||
      { cat "$scratch/analyzer" >&2; fail "colmap model_analyzer failed"; }
    grep -qE 'Images: *6$' "$scratch/analyzer" || { cat "$scratch/analyzer" >&2; fail "model_analyzer: not 6 images"; }
    grep -qE "Points: *$n\$" "$scratch/analyzer" || { cat "$scratch/analyzer" >&2; fail "model_analyzer: not $n points"; }
    mkdir -p "$dir/colmap-bin"
    QT_QPA_PLATFORM=offscreen colmap model_converter --input_path "$sp" \
      --output_path "$dir/colmap-bin" --output_type BIN >"$scratch/converter" 2>&1 ||
      { cat "$scratch/converter" >&2; fail "colmap model_converter failed"; }
    [[ -s $dir/colmap-bin/points3D.bin ]] || fail "model_converter wrote no points3D.bin"
  else
    echo "skipped: colmap not installed"
    skipped=1
  fi
elif [[ $case == scene ]]; then
  # The dining-plate example's edits at this size: cut, paint (the wall), copy, paste, move
  # and turn the copy.
  run_ok "ibr-paint" "$bin/ibr-paint" -s "$src" -i "$dir/cut.json" --box 40,10,70,30 \
    --color "#c81010" -o "$dir/painted.json"
  run_ok "ibr-cut --copy" "$bin/ibr-cut" -s "$src" -i "$dir/painted.json" --box 5,40,30,60 \
    --copy -o "$dir/copied.json"
  run_ok "ibr-paste" "$bin/ibr-paste" -s "$src" -i "$dir/copied.json" --name copy \
    -o "$dir/pasted.json"
  run_ok "ibr-layer move" "$bin/ibr-layer" -s "$src" -i "$dir/pasted.json" -o "$dir/edited.json" \
    move --translate 0.3,0,0 --rotate y,20
  # The edits show: each changes the render.
  for a in cut painted edited; do
    run_ok "ibr-render $a" "$bin/ibr-render" -s "$src" -i "$dir/$a.json" --from-ref ref0 \
      --mode point -o "$dir/$a.png"
  done
  for ab in "cut painted" "painted edited"; do
    read -r a b <<<"$ab"
    db=$("$testbin/image-psnr" "$dir/$a.png" "$dir/$b.png")
    [[ $db != inf ]] || fail "$b looks as $a does: the edit did nothing"
  done
  run_ok "ibr-export scene" "$bin/ibr-export" -s "$src" -i "$dir/edited.json" --format scene \
    -o "$dir/flat" --stats
  grep -q '"components":12' "$scratch/stderr" ||
    { show "$scratch" >&2; fail "--stats: not 12 components (6 references in 2 layers)"; }
  no_temp_files "$dir"
  [[ -f $dir/flat/scene.json ]] || fail "no scene.json"
  grep -qF '"name": "copy.ref0"' "$dir/flat/scene.json" || fail "no component copy.ref0"
  run_ok "ibr-export scene again" "$bin/ibr-export" -s "$src" -i "$dir/edited.json" \
    --format scene -o "$dir/flat2" -q
  diff -r -- "$dir/flat" "$dir/flat2" >/dev/null || fail "two exports of the same input differ"
  # The state as the scene bakes it: inactive layers not dimmed.
  run_ok "ibr-layer dim off" "$bin/ibr-layer" -s "$src" -i "$dir/edited.json" \
    -o "$dir/undimmed.json" dim off
  for mode in point triangle; do
    for from in "--from-ref ref0" "--from-ref ref3"; do
      # shellcheck disable=SC2086
      run_ok "ibr-render state" "$bin/ibr-render" -s "$src" -i "$dir/undimmed.json" $from \
        --references all --mode $mode -o "$dir/state.png"
      # shellcheck disable=SC2086
      run_ok "ibr-render flat" "$bin/ibr-render" -s "$dir/flat/scene.json" $from \
        --references all --mode $mode -o "$dir/flat.png"
      psnr_at_least 45 "$dir/flat.png" "$dir/state.png" "flattened scene, $mode, $from"
    done
  done
elif [[ $case == progress ]]; then
  command -v script >/dev/null || { echo "skipped: script (util-linux) not installed"; exit 77; }
  script -qec "$(printf '%q ' "$bin/ibr-export" -s "$src" -i "$dir/cut.json" --format nerfstudio -o "$dir/tty")" \
    /dev/null >"$scratch/tty" </dev/null || { cat "$scratch/tty" >&2; fail "ibr-export on a terminal failed"; }
  grep -q $'\r' "$scratch/tty" || fail "no carriage return on a terminal: $(cat -v "$scratch/tty")"
  grep -qE '\[#{20}\] 6/6 frames in [0-9.]+ s' "$scratch/tty" ||
    fail "no finished bar: $(cat -v "$scratch/tty")"
  grep -q 'ibr-export: frame' "$scratch/tty" && fail "one line per frame on a terminal"
  script -qec "$(printf '%q ' "$bin/ibr-export" -s "$src" -i "$dir/cut.json" --format nerfstudio -o "$dir/tty" --force -q)" \
    /dev/null >"$scratch/tty" </dev/null || fail "ibr-export -q on a terminal failed"
  [[ ! -s $scratch/tty ]] || fail "-q printed on a terminal: $(cat -v "$scratch/tty")"
else
  run_ok "ibr-export ply" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" --format ply \
    -o "$dir/a.ply" --stats
  n=$(sed -nE 's/.*"points":([0-9]+).*/\1/p' "$scratch/stderr")
  w=$(sed -nE 's/.*"pixels_warped":([0-9]+).*/\1/p' "$scratch/stderr")
  [[ -n $n && $n -gt 1000 && $n == "$w" ]] || { show "$scratch" >&2; fail "points $n, pixels $w"; }
  header=$(head -c 400 -- "$dir/a.ply" | sed -n '1,/^end_header$/p')
  [[ $header == *$'format binary_little_endian 1.0'* && $header == *"element vertex $n"* &&
    $header == *$'property uchar blue\nend_header' ]] || fail "unexpected PLY header: $header"
  hb=$(($(printf '%s\n' "$header" | wc -c)))
  [[ $(stat -c %s -- "$dir/a.ply") -eq $((hb + 15 * n)) ]] || fail "PLY size is not header + $n x 15"
  run_ok "ibr-export ply again" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" --format ply \
    -o "$dir/b.ply"
  cmp -s -- "$dir/a.ply" "$dir/b.ply" || fail "two exports of the same input differ"
  no_temp_files "$dir"
  run_ok "ibr-export ply --normals" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" \
    --format ply --normals -o "$dir/n.ply"
  grep -qa '^property float nz$' "$dir/n.ply" || fail "--normals: no nz property"
  [[ $(stat -c %s -- "$dir/n.ply") -gt $((hb + 27 * n)) ]] || fail "--normals: file too small"
  run_ok "ibr-export ply --linear-colors --normals" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" \
    --format ply --linear-colors --normals -o "$dir/l.ply"
  hl=$(head -c 600 -- "$dir/l.ply" | sed -n '1,/^end_header$/p')
  [[ $hl == *$'property uchar blue\nproperty float red_linear\nproperty float green_linear\nproperty float blue_linear\nproperty float nx'* ]] ||
    fail "--linear-colors: unexpected header: $hl"
  [[ $(stat -c %s -- "$dir/l.ply") -eq $(($(printf '%s\n' "$hl" | wc -c) + 39 * n)) ]] ||
    fail "--linear-colors --normals: PLY size is not header + $n x 39"
  run_ok "ibr-export ply --voxel" "$bin/ibr-export" -s "$src" -i "$dir/cut.json" \
    --format ply --voxel 0.05 -o "$dir/v.ply" --stats
  m=$(sed -nE 's/.*"points":([0-9]+).*/\1/p' "$scratch/stderr")
  [[ -n $m && $m -gt 0 && $m -lt $n ]] || fail "--voxel: $m points, not fewer than $n"
  # Debian's python3-open3d is in the system python3's packages: that one too, where the
  # python3 on PATH is another.
  py=
  for p in python3 /usr/bin/python3; do
    command -v "$p" >/dev/null && "$p" -c "import open3d" 2>/dev/null && { py=$p; break; }
  done
  if [[ -n $py ]]; then
    got=$("$py" -c "import open3d, sys; print(len(open3d.io.read_point_cloud(sys.argv[1]).points))" \
      "$dir/a.ply") || fail "open3d cannot read the PLY"
    [[ $got == "$n" ]] || fail "open3d reads $got points, expected $n"
    got=$("$py" -c "import open3d, sys; c = open3d.io.read_point_cloud(sys.argv[1]); print(len(c.points), c.has_colors(), c.has_normals())" \
      "$dir/l.ply") || fail "open3d cannot read the --linear-colors PLY"
    [[ $got == "$n True True" ]] || fail "open3d reads the --linear-colors PLY as: $got"
  else
    echo "skipped: python3-open3d not installed"
    skipped=1
  fi
fi
# A client that is not installed: the rest passed, and ctest reports the test skipped (77).
[[ $skipped == 1 ]] && exit 77
echo "ok"
