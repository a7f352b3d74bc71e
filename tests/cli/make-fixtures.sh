#!/usr/bin/env bash
# make-fixtures.sh MAKE_ANALYTIC_SCENE DATA_DIR
#
# The data of the CLI tests (ctest fixture "ibr_cli_data"): the analytic scene in the four
# input formats, and bad inputs made from them by copying and editing (sed, printf, head).
# Layout under DATA_DIR (every test runs with DATA_DIR as its working directory):
#   native/ transforms/ colmap/ list/   make-analytic-scene FORMAT DIR (3 views, 160x120)
#   bad/                                broken manifests and inputs (paths like ../native/...)
#   out/                                outputs of the success tests
#   err/                                one fresh folder per error test (expect-error.sh)
# Needs bash and coreutils/sed only.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: make-fixtures.sh MAKE_ANALYTIC_SCENE DATA_DIR" >&2
  exit 2
fi
make_scene=$1
data=$2

rm -rf "$data"
mkdir -p "$data"
cd "$data"

for format in native transforms colmap list; do
  "$make_scene" "$format" "$format" 3 160 120
done
mkdir -p out err bad
cd bad

# --- native manifests ---------------------------------------------------------------------
# manifest FILE CAMERA [COLOR] [DEPTH] [DEPTH_KIND]
manifest() {
  cat >"$1" <<EOF
{
  "ibr_scene": 1,
  "name": "bad",
  "units": "m",
  "components": [
    {
      "name": "ref0",
      "color": "${3:-../native/ref0.png}",
      "depth": "${4:-../native/ref0.exr}",
      "depth_kind": "${5:-z}",
      "camera": $2
    }
  ]
}
EOF
}
look_at='{"look_at": {"eye": [0, 1, 5], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov_deg": 55}}'
# pinhole CAMERA with the given focal lengths and 4x4 world_from_camera rows
pinhole() {
  printf '{"pinhole": {"fx": %s, "fy": %s, "cx": 80, "cy": 60, "axes": "opencv", "world_from_camera": %s}}' \
    "$1" "$2" "$3"
}
identity_pose='[[1, 0, 0, 0], [0, 1, 0, 1], [0, 0, 1, 5], [0, 0, 0, 1]]'

manifest ok.json "$look_at"
manifest missing_color.json "$look_at" ../native/nope.png
manifest missing_depth.json "$look_at" ../native/ref0.png ../native/nope.exr
manifest unknown_camera_field.json \
  '{"look_at": {"eye": [0, 1, 5], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov_deg": 55}, "lens": 3}'
manifest two_camera_forms.json \
  '{"look_at": {"eye": [0, 1, 5], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov_deg": 55}, "eyep": [0, 1, 5], "P": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}'
manifest no_camera_form.json '{}'
manifest not_orthonormal.json "$(pinhole 150 150 '[[1, 0.2, 0, 0], [0, 1, 0, 1], [0, 0, 1, 5], [0, 0, 0, 1]]')"
manifest reflection.json "$(pinhole 150 150 '[[-1, 0, 0, 0], [0, 1, 0, 1], [0, 0, 1, 5], [0, 0, 0, 1]]')"
manifest singular_p.json '{"eyep": [0, 1, 5], "P": [[1, 0, 0], [0, 1, 0], [1, 1, 0]]}'
manifest zero_focal.json "$(pinhole 0 150 "$identity_pose")"
manifest negative_focal.json "$(pinhole 150 -150 "$identity_pose")"
manifest bad_depth_kind.json "$look_at" ../native/ref0.png ../native/ref0.exr disparity

# A color PNG given as depth: integer data without depth_scale (likely millimetres), and
# with a depth_scale its three channels differ (a color image).
manifest integer_depth.json "$look_at" ../native/ref0.png ../native/ref1.png
manifest color_as_depth.json "$look_at" ../native/ref0.png ../native/ref1.png
sed -i 's/"depth_kind": "z",/"depth_kind": "z", "depth_scale": 1,/' color_as_depth.json

# An all-zero depth map: a COLMAP dense map (header "W&H&C&" then float32 zeros).
printf '160&120&1&' >zeros.bin
head -c $((160 * 120 * 4)) /dev/zero >>zeros.bin
manifest depth_all_invalid.json "$look_at" ../native/ref0.png zeros.bin
# A depth map of another size (80x60) than the color image (160x120).
printf '80&60&1&' >small.bin
head -c $((80 * 60 * 4)) /dev/zero >>small.bin
manifest size_mismatch.json "$look_at" ../native/ref0.png small.bin

# A text file with an image's name.
printf 'this is not an image\n' >x.png
manifest unreadable_image.json "$look_at" x.png

# A PNG cut short inside its image data (the header still reads).
head -c 2000 ../native/ref0.png >truncated.png
manifest truncated_png.json "$look_at" truncated.png

# Edits of ok.json (its line 3 is '  "name": "bad",').
sed 's/"ibr_scene": 1/"ibr_scene": 2/' ok.json >version_2.json
sed '/"ibr_scene": 1,/d' ok.json >not_a_manifest.json
sed '3s/,$//' ok.json >malformed.json           # missing comma: error on line 4
sed '3a\  "name": "again",' ok.json >duplicate_key.json  # the duplicate is line 4
sed '3a\  "colour": "red",' ok.json >unknown_field.json
# Two components with the same name.
sed -e 's/"components": \[/"components": [\n    {"name": "ref0", "color": "..\/native\/ref0.png", "depth": "..\/native\/ref0.exr", "depth_kind": "z", "camera": {"look_at": {"eye": [0, 1, 5], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov_deg": 55}}},/' \
  ok.json >duplicate_name.json

# --- transforms.json variants (paths rewritten to reach ../transforms) --------------------
retarget() { sed -e 's#"images/#"../transforms/images/#' -e 's#"depth/#"../transforms/depth/#' \
  ../transforms/transforms.json; }
retarget >tf_ok.json
retarget | sed '/"depth_file_path": "..\/transforms\/depth\/ref1.exr",/d' >tf_no_depth_path.json
retarget | sed 's#images/ref1.png#images/nope.png#' >tf_missing_color.json
retarget | sed 's#depth/ref2.exr#depth/nope.exr#' >tf_missing_depth.json

# --- COLMAP variants -----------------------------------------------------------------------
mkdir -p colmap_opencv/sparse colmap_depth_missing
sed -E 's/^([0-9]+) PINHOLE (.*)$/\1 OPENCV \2 0 0 0 0/' ../colmap/sparse/cameras.txt \
  >colmap_opencv/sparse/cameras.txt
cp ../colmap/sparse/images.txt colmap_opencv/sparse/images.txt
cp ../colmap/depth/ref0.png.geometric.bin ../colmap/depth/ref2.png.geometric.bin colmap_depth_missing/
# Intrinsics for another size (320x240) than the images (160x120).
mkdir -p colmap_wrong_size/sparse colmap_missing_color/sparse
sed -E 's/^([0-9]+) PINHOLE 160 120 /\1 PINHOLE 320 240 /' ../colmap/sparse/cameras.txt \
  >colmap_wrong_size/sparse/cameras.txt
cp ../colmap/sparse/images.txt colmap_wrong_size/sparse/images.txt
# images.txt naming an image that is not in the image folder.
cp ../colmap/sparse/cameras.txt colmap_missing_color/sparse/cameras.txt
sed 's/ ref1.png$/ nope.png/' ../colmap/sparse/images.txt >colmap_missing_color/sparse/images.txt
cp ../colmap/depth/ref0.png.geometric.bin ../colmap/depth/ref2.png.geometric.bin colmap_missing_color/
cp ../colmap/depth/ref1.png.geometric.bin colmap_missing_color/nope.png.geometric.bin

# --- thesis list variants ------------------------------------------------------------------
printf '# one path only on line 3\n../list/ref0.png ../list/ref0_range.exr\n../list/ref1.png\n' \
  >list_one_path.txt
# native/ref0.exr is a depth EXR without the ibr:eyep / ibr:P header attributes.
printf '../native/ref0.png ../native/ref0.exr\n' >list_no_eyep.txt

# --- truncated and corrupted files of each format a scene is read from ----------------------
# half_of FILE: the first half of FILE's bytes (a write or a download cut short).
half_of() { head -c $(($(stat -c %s -- "$1") / 2)) -- "$1"; }
# EXR depth: cut in half; its magic number overwritten; 64 bytes of 0xff in the middle of its
# (zip-compressed) pixel data.
half_of ../native/ref0.exr >truncated.exr
manifest truncated_exr.json "$look_at" ../native/ref0.png truncated.exr
{ printf 'XXXX'; tail -c +5 ../native/ref0.exr; } >bad_magic.exr
manifest exr_bad_magic.json "$look_at" ../native/ref0.png bad_magic.exr
cp ../native/ref0.exr corrupt.exr
printf '\xff%.0s' {1..64} |
  dd of=corrupt.exr bs=1 seek=$(($(stat -c %s corrupt.exr) / 2)) conv=notrunc status=none
manifest exr_corrupt.json "$look_at" ../native/ref0.png corrupt.exr
# COLMAP depth map cut in half.
half_of ../colmap/depth/ref0.png.geometric.bin >truncated.bin
manifest truncated_colmap_depth.json "$look_at" ../native/ref0.png truncated.bin
# A manifest and a transforms.json cut in half.
half_of ok.json >truncated_manifest.json
half_of tf_ok.json >tf_truncated.json
# COLMAP text models: cameras.txt cut inside its first camera line (after 60 bytes: the
# comment and "1 PINHOLE 160 120 fx fy"), images.txt cut 30 bytes before its end.
mkdir -p colmap_cameras_truncated/sparse colmap_images_truncated/sparse
head -c 60 ../colmap/sparse/cameras.txt >colmap_cameras_truncated/sparse/cameras.txt
cp ../colmap/sparse/images.txt colmap_cameras_truncated/sparse/images.txt
cp ../colmap/sparse/cameras.txt colmap_images_truncated/sparse/cameras.txt
head -c $(($(stat -c %s ../colmap/sparse/images.txt) - 30)) ../colmap/sparse/images.txt \
  >colmap_images_truncated/sparse/images.txt

# Sanity: the edits above must have changed what they meant to.
has() { grep -q -- "$1" "$2" || { echo "make-fixtures: $2 lacks '$1'" >&2; exit 1; }; }
lacks() { if grep -q -- "$1" "$2"; then echo "make-fixtures: $2 still has '$1'" >&2; exit 1; fi; }
count() {
  local n
  n=$(grep -c -- "$1" "$2" || true)
  [[ $n -eq $3 ]] || { echo "make-fixtures: $2 has '$1' $n times, not $3" >&2; exit 1; }
}
has OPENCV colmap_opencv/sparse/cameras.txt
has 'PINHOLE 320 240' colmap_wrong_size/sparse/cameras.txt
has ' nope.png$' colmap_missing_color/sparse/images.txt
count depth_file_path tf_no_depth_path.json 2
has images/nope.png tf_missing_color.json
has depth/nope.exr tf_missing_depth.json
has '"ibr_scene": 2' version_2.json
lacks ibr_scene not_a_manifest.json
lacks '"bad",$' malformed.json
count '"name"' duplicate_key.json 3
count '"name": "ref0"' duplicate_name.json 2
[[ $(stat -c %s zeros.bin) -eq $((10 + 160 * 120 * 4)) ]]
[[ $(head -c 4 bad_magic.exr) == XXXX && $(stat -c %s bad_magic.exr) -eq $(stat -c %s ../native/ref0.exr) ]]
cmp -s corrupt.exr ../native/ref0.exr && { echo "make-fixtures: corrupt.exr is intact" >&2; exit 1; }
[[ $(stat -c %s corrupt.exr) -eq $(stat -c %s ../native/ref0.exr) ]]
echo "make-fixtures: wrote $data"
