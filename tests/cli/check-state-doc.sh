#!/usr/bin/env bash
# check-state-doc.sh IBR_SYNTH IBR_CUT STATE_MD: the Python mask decoder that docs/state.md
# shows (its ```python block, run as written) decodes the masks of a state the tools wrote: a
# box cut from a teapot's reference view. Every mask covers its image exactly, gives as many
# on-pixels as the suite's own decoder (lib.sh mask_count), the layer's and the clipboard's
# masks of one component are disjoint and together all pixels, and the pixels cut from the
# view's own reference lie inside the box. 77 (skipped) without python3.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
synth=$1 cut=$2 doc=$3
command -v python3 >/dev/null || { echo "skipped: python3 not found"; exit 77; }
new_scratch
sed -n '/^```python$/,/^```$/p' "$doc" | sed '1d;$d' >"$scratch/decode.py"
grep -q '^def decode_mask' "$scratch/decode.py" || fail "$doc: no python block defining decode_mask"
run_capture "$scratch" "$synth" teapot -o "$scratch/scene" --views 2 --size 64x48 -q
expect_rc 0 "$scratch" "ibr-synth teapot"
run_capture "$scratch" "$cut" -s "$scratch/scene/scene.json" --box 20,14,44,34 -o "$scratch/cut.json"
expect_rc 0 "$scratch" "ibr-cut --box"
state=$scratch/cut.json
# The suite's decoder, for comparison: "COMPONENT COUNT" per mask of layer 0 and the clipboard.
for part in 0 clipboard; do
  while read -r comp text; do
    echo "$part $comp $(mask_count "$text" $((64 * 48)))"
  done < <(state_masks "$state" "$part")
done >"$scratch/expected"
[[ -s $scratch/expected ]] || fail "$state: no masks found"
cat >"$scratch/check.py" <<'PY'
import json, sys
exec(open(sys.argv[1]).read())  # docs/state.md's decode_mask, as written there
state = json.load(open(sys.argv[2]))
sizes = {c["name"]: (c["width"], c["height"]) for c in state["components"]}
expected = {}
for line in open(sys.argv[3]):
    part, comp, count = line.split()
    expected[(part, comp)] = int(count)
box = (20, 14, 44, 34)
padded = 0
def masks(sublayers):
    out = {}
    for sub in sublayers:
        for comp, text in sub["masks"].items():
            w, h = sizes[comp]
            bits = decode_mask(text, w, h)
            prev = out.get(comp, [False] * (w * h))
            out[comp] = [a or b for a, b in zip(prev, bits)]
            global padded
            if text.startswith("rle:") and len(text[4:]) % 4:
                padded += 1
    return out
layer = masks(state["layers"][0]["sublayers"])
clip = masks(state["clipboard"]["sublayers"])
for part, decoded in (("0", layer), ("clipboard", clip)):
    for comp, bits in decoded.items():
        want = expected.get((part, comp))
        if want is not None and sum(bits) != want:
            sys.exit(f"{part} {comp}: {sum(bits)} on-pixels decoded, the suite's decoder says {want}")
for comp, (w, h) in sizes.items():
    a, b = layer.get(comp), clip.get(comp)
    if a is None or b is None:
        sys.exit(f"{comp}: no mask in layer 0 or the clipboard")
    if any(x and y for x, y in zip(a, b)):
        sys.exit(f"{comp}: a pixel is both in layer 0 and in the clipboard")
    if not all(x or y for x, y in zip(a, b)):
        sys.exit(f"{comp}: a pixel is in neither layer 0 nor the clipboard")
first = state["components"][0]["name"]
w, h = sizes[first]
cut = [k for k, on in enumerate(clip[first]) if on]
if not cut:
    sys.exit(f"{first}: nothing cut")
outside = [k for k in cut if not (box[0] <= k % w < box[2] and box[1] <= k // w < box[3])]
if outside:
    sys.exit(f"{first}: {len(outside)} cut pixels outside the box")
print(f"ok: {len(cut)} pixels cut from {first}, {len(sizes)} components, "
      f"{padded} masks whose base64 needed padding")
PY
python3 "$scratch/check.py" "$scratch/decode.py" "$state" "$scratch/expected" || fail "docs/state.md's decoder"
