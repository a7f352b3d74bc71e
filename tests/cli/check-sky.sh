#!/usr/bin/env bash
# check-sky.sh BIN_DIR TESTBIN_DIR   (BIN_DIR holds the ibr tools, TESTBIN_DIR
# make-analytic-scene)
#
# The sky (core/conventions.hpp, SKY) on the analytic scene as transforms.json whose top fifth
# of every image is sky at Blender's 1e10 (3 views of 160x120):
#   - ibr-scene --from-transforms finds it: one warning line naming the value and the share,
#     depth_max 1e10 on every component; with --depth-max 1e9 no warning and depth_max 1e9
#   - ibr-scene --check: "sky 20.00%" on every line, the depth range that of the surfaces
#     (under 100 m); --json: sky_fraction 0.2
#   - ibr-info: the extent within the scene's 8 m; --json likewise
#   - ibr-export --format ply: the points --stats counts are the surface pixels (valid but
#     sky), all within the scene; nerfstudio with 16-bit PNG depth succeeds (the sky's depth is
#     0, counted in --stats sky_pixels and a line); colmap too
#   - ibr-render of ref0 draws the sky (every pixel of it covered) in both modes
#   - ibr-cut of a box in the sky hits nothing (exit 1), the sky is no surface
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-sky.sh BIN_DIR TESTBIN_DIR" >&2; exit 2; }
bin=$1
testbin=$2
new_scratch
d=$scratch/sky
run_out() {  # run_out WHAT COMMAND...: exit 0, stdout kept in $scratch/stdout
  local what=$1
  shift
  run_capture "$scratch" "$@"
  expect_rc 0 "$scratch" "$what"
}
"$testbin/make-analytic-scene" transforms-sky "$d" 3 || fail "make-analytic-scene"

run_capture "$scratch" "$bin/ibr-scene" --from-transforms "$d/transforms.json" -o "$d/scene.json" -q
expect_rc 0 "$scratch" "ibr-scene --from-transforms"
[[ $(wc -l <"$scratch/stderr") -eq 1 ]] &&
  grep -q '^ibr-scene: warning: sky (no ray hit) taken from the depth: 1e+10 on 11520 pixels of 3 components (20.00%)' "$scratch/stderr" ||
  { show "$scratch" >&2; fail "no warning of the sky found"; }
[[ $(grep -c '"depth_max": 10000000000.0' "$d/scene.json") -eq 3 ]] || fail "depth_max 1e10 not on every component"
run_capture "$scratch" "$bin/ibr-scene" --from-transforms "$d/transforms.json" -o "$d/given.json" \
  --depth-max 1e9
expect_rc 0 "$scratch" "ibr-scene --depth-max 1e9"
grep -q warning "$scratch/stderr" && { show "$scratch" >&2; fail "--depth-max: a warning"; }
[[ $(grep -c '"depth_max": 1000000000.0' "$d/given.json") -eq 3 ]] || fail "--depth-max 1e9 not written"

run_out "ibr-scene --check" "$bin/ibr-scene" --check "$d/scene.json"
[[ $(grep -c '  sky 20.00%  depth [0-9.]* \.\. [0-9]\{1,2\}\.[0-9]* m$' "$scratch/stdout") -eq 3 ]] ||
  { show "$scratch" >&2; fail "--check: not sky 20% and a surface depth range on every line"; }
run_out "ibr-scene --check --json" "$bin/ibr-scene" --check "$d/scene.json" --json
cp "$scratch/stdout" "$scratch/check.json"
python3 - "$scratch/check.json" <<'PY' || fail "--check --json: sky_fraction"
import json, sys
for c in json.load(open(sys.argv[1])):
    assert abs(c["sky_fraction"] - 0.2) < 1e-12 and c["depth_max"] < 100, c
PY

run_out "ibr-info" "$bin/ibr-info" -s "$d/scene.json"
grep -q '^extent: ' "$scratch/stdout" || fail "ibr-info: no extent"
run_out "ibr-info --json" "$bin/ibr-info" -s "$d/scene.json" --json
python3 - "$scratch/stdout" <<'PY' || fail "ibr-info --json: the extent holds the sky"
import json, sys
e = json.load(open(sys.argv[1]))["extent"]
for c in e["components"] + e["layers"]:
    assert all(abs(v) <= 8.01 for v in c["min"] + c["max"]), c
PY

run_ok "ibr-export --format ply" "$bin/ibr-export" -s "$d/scene.json" --format ply \
  -o "$scratch/sky.ply" --stats
points=$(json_int "$scratch/stderr" points)
surface=$(python3 -c "import json,sys; print(round(sum(c['valid_fraction'] for c in json.load(open(sys.argv[1]))) * 160 * 120))" "$scratch/check.json")
[[ $points -eq $surface ]] || fail "PLY: $points points, the surface pixels are $surface"
python3 - "$scratch/sky.ply" <<'PY' || fail "PLY: a point off the scene"
import struct, sys
data = open(sys.argv[1], "rb").read()
head, body = data.split(b"end_header\n", 1)
n = int([l for l in head.split(b"\n") if l.startswith(b"element vertex")][0].split()[2])
for k in range(n):
    x, y, z = struct.unpack_from("<fff", body, k * 15)
    assert max(abs(x), abs(y), abs(z)) <= 8.01, (x, y, z)
PY
run_ok "ibr-export --format nerfstudio" "$bin/ibr-export" -s "$d/scene.json" \
  --format nerfstudio -o "$scratch/ns" --stats
[[ $(json_int "$scratch/stderr" sky_pixels) -gt 0 ]] || { show "$scratch" >&2; fail "nerfstudio: no sky_pixels"; }
grep -q '^ibr-export: [0-9]* frame pixels of sky written with depth 0 (no depth)$' "$scratch/stderr" ||
  { show "$scratch" >&2; fail "nerfstudio: no line of the sky"; }
run_ok "ibr-export --format colmap" "$bin/ibr-export" -s "$d/scene.json" --format colmap \
  -o "$scratch/colmap" -q

for mode in triangle point; do
  run_ok "ibr-render $mode" "$bin/ibr-render" -s "$d/scene.json" --from-ref ref0 --mode "$mode" \
    -o "$scratch/$mode.png"
  PYTHONPATH=$(dirname -- "$0") python3 - "$scratch/$mode.png" <<'PY' || fail "$mode: the sky is not drawn"
import sys
from read_png import read_png
w, h, ch, rows = read_png(sys.argv[1])
for y in range(h // 5):  # the sky rows: opaque sky blue (sRGB 137, 179, 243 of 0.25, 0.45, 0.9)
    for x in range(w):
        r, g, b, a = rows[y][4 * x : 4 * x + 4]
        assert a == 255 and b > 200 and r < 160, (x, y, r, g, b, a)
PY
done

run_capture "$scratch" "$bin/ibr-cut" -s "$d/scene.json" --box 10,2,150,20 -o "$scratch/cut.json"
expect_rc 1 "$scratch" "ibr-cut of the sky"
grep -qi 'hit' "$scratch/stderr" || { show "$scratch" >&2; fail "ibr-cut of the sky: not a 'hits nothing'"; }
exit 0
