#!/usr/bin/env bash
# check-inputs-unchanged.sh IBR_SCENE IBR_INFO   (run in the fixture folder)
# The tools never modify their inputs: md5sums of every input file (and the list of files in
# the input folders) are the same before and after conversions, --check and ibr-info.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 2 ]] || { echo "usage: check-inputs-unchanged.sh IBR_SCENE IBR_INFO" >&2; exit 2; }
ibr_scene=$1
ibr_info=$2
new_scratch
inputs=(native transforms colmap list)
sums() { find "${inputs[@]}" -print0 | LC_ALL=C sort -z | xargs -0 md5sum -- 2>/dev/null; find "${inputs[@]}" | LC_ALL=C sort; }
sums >"$scratch/before"
[[ $(grep -c ' ' "$scratch/before") -gt 20 ]] || fail "too few input files found"
out=out/unchanged
rm -rf -- "$out"
mkdir -p -- "$out"
run() {
  run_capture "$scratch" "$@"
  expect_rc 0 "$scratch" "$*"
}
run "$ibr_scene" --from-transforms transforms/transforms.json -o "$out/t.json"
run "$ibr_scene" --from-colmap colmap/sparse --depth-dir colmap/depth -o "$out/c.json"
run "$ibr_scene" --from-list list/list.txt -o "$out/l.json"
run "$ibr_scene" --check native/scene.json
run "$ibr_info" -s native/scene.json --json --sheet "$out/sheet.png"
sums >"$scratch/after"
diff "$scratch/before" "$scratch/after" >&2 || fail "input files changed"
echo "ok: $(grep -c . "$scratch/before") input entries unchanged"
