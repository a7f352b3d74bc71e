#!/usr/bin/env bash
# check-snakemake.sh BIN_DIR EXAMPLES   (run in the fixture folder; BIN_DIR holds the ibr tools)
#
# examples/snakemake/Snakefile under Debian 12's snakemake (7.21), as `snakemake --cores 2`,
# scaled down (16 frames of 96x72 in 4 shards): it writes the edited state, the orbit, each
# shard's 4 frames and the sheet; the 16 frames are, byte for byte, what one ibr-render
# --path process writes; running it again has nothing to do (snakemake -n); forced to pack
# the scene again, it re-runs every later step, to the same frames; nothing is written in
# examples/snakemake. "skipped: snakemake not installed" without it.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-snakemake.sh BIN_DIR EXAMPLES" >&2; exit 2; }
bin=$(cd -- "$1" && pwd)
snakefile=$(cd -- "$2/snakemake" && pwd)/Snakefile
command -v snakemake >/dev/null || { echo "skipped: snakemake not installed"; exit 77; }
dir=$PWD/out/snakemake
rm -rf -- "$dir"
mkdir -p -- "$dir/work" "$dir/one"
new_scratch
listing() { (cd -- "$(dirname -- "$snakefile")" && find . | LC_ALL=C sort); }
before=$(listing)

config=(bin="$bin" out=. frames=16 shards=4 size=96x72 mode=point)
run_capture "$scratch" snakemake -s "$snakefile" -d "$dir/work" --cores 2 -q --config "${config[@]}"
expect_rc 0 "$scratch" "snakemake"
w=$dir/work
for f in edited.json orbit.json sheet.png; do [[ -s $w/$f ]] || fail "snakemake did not write $f"; done
for i in 1 2 3 4; do
  [[ $(ls -- "$w/shards/$i" | wc -l) -eq 4 ]] || fail "shard $i: not 4 frames: $(ls -- "$w/shards/$i")"
done
[[ $(png_info "$w/sheet.png" | cut -d' ' -f3-) == "8 2" ]] || fail "sheet.png: not an 8-bit RGB PNG"
run_ok "ibr-render --path, one process" "$bin/ibr-render" -s "$w/dining/scene.json" \
  -i "$w/edited.json" --path "$w/orbit.json" -o "$dir/one/frame_%05d.png" --mode point -q
mapfile -t sharded < <(for i in 1 2 3 4; do ls -d -- "$w/shards/$i"/frame_*.png; done)
[[ ${#sharded[@]} -eq 16 ]] || fail "not 16 frames in the shards"
for f in "${sharded[@]}"; do
  cmp -s -- "$f" "$dir/one/$(basename -- "$f")" || fail "$f differs from the one-process render"
done
run_capture "$scratch" snakemake -s "$snakefile" -d "$w" --cores 2 -n --config "${config[@]}"
expect_rc 0 "$scratch" "snakemake -n"
grep -q 'Nothing to be done' "$scratch/stdout" "$scratch/stderr" ||
  { show "$scratch" >&2; fail "running again would do something"; }
# A re-run of the packing step (as after a change to its rule) writes the packed scene's
# folder again and every later step, to the same frames.
run_capture "$scratch" snakemake -s "$snakefile" -d "$w" --cores 2 -q --forcerun scene \
  --config "${config[@]}"
expect_rc 0 "$scratch" "snakemake --forcerun scene"
for f in "${sharded[@]}"; do
  cmp -s -- "$f" "$dir/one/$(basename -- "$f")" || fail "$f differs after the re-run"
done
[[ $(listing) == "$before" ]] || fail "something was written in examples/snakemake"
echo "ok"
