#!/usr/bin/env bash
# check-keeps-output.sh IBR_SCENE IBR_INFO   (run in the fixture folder)
# A failed command leaves an existing output file as it was (docs/design.md §5.3): a conversion and
# a contact sheet that fail do not replace or truncate the file they were asked to write.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 2 ]] || { echo "usage: check-keeps-output.sh IBR_SCENE IBR_INFO" >&2; exit 2; }
ibr_scene=$1
ibr_info=$2
new_scratch
dir=out/keep
rm -rf -- "$dir"
mkdir -p -- "$dir"
printf 'precious\n' >"$dir/scene.json"
printf 'precious\n' >"$dir/sheet.png"
run_capture "$scratch" "$ibr_scene" --from-transforms bad/tf_missing_color.json -o "$dir/scene.json"
expect_rc 1 "$scratch" "failing conversion"
run_capture "$scratch" "$ibr_scene" --from-colmap bad/colmap_opencv/sparse --image-dir colmap/images \
  --depth-dir colmap/depth -o "$dir/scene.json"
expect_rc 1 "$scratch" "failing colmap conversion"
run_capture "$scratch" "$ibr_info" -s bad/missing_color.json --sheet "$dir/sheet.png"
expect_rc 1 "$scratch" "failing ibr-info --sheet"
for f in scene.json sheet.png; do
  [[ $(<"$dir/$f") == precious ]] || fail "$dir/$f was modified by a failed command"
done
no_temp_files "$dir"
[[ $(find "$dir" -mindepth 1 | wc -l) -eq 2 ]] || fail "files appeared in $dir: $(ls -A "$dir")"
echo "ok: failed commands left existing outputs alone"
