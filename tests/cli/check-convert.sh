#!/usr/bin/env bash
# check-convert.sh IBR_SCENE FORMAT   (run in the fixture folder)
#
# Converts the analytic scene given as FORMAT (transforms | colmap | list) into a manifest
# written to another folder than the inputs (out/FORMAT/sub/scene.json), then checks that:
#   - the conversion exits 0, prints nothing on stdout and one "wrote" line on stderr;
#   - every path written in the manifest is relative to the manifest's folder;
#   - no temporary file is left; converting again gives the same bytes;
#   - `ibr-scene --check` of the result, run from another working directory, exits 0 and
#     prints one line per component.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-convert.sh IBR_SCENE FORMAT" >&2; exit 2; }
ibr_scene=$1
format=$2
data=$PWD
new_scratch

case $format in
  transforms) args=(--from-transforms transforms/transforms.json) ;;
  colmap) args=(--from-colmap colmap/sparse --depth-dir colmap/depth) ;;
  list) args=(--from-list list/list.txt) ;;
  *) fail "unknown format $format" ;;
esac
out_dir=out/$format/sub
rm -rf -- "out/$format"
mkdir -p -- "$out_dir"
out=$out_dir/scene.json

run_capture "$scratch" "$ibr_scene" "${args[@]}" -o "$out"
expect_rc 0 "$scratch" "conversion"
[[ ! -s $scratch/stdout ]] || { show "$scratch"; fail "conversion printed on stdout"; }
[[ $(<"$scratch/stderr") == "ibr-scene: wrote $out (3 components)" ]] ||
  { show "$scratch"; fail "unexpected conversion message"; }
[[ -s $out ]] || fail "$out not written"
no_temp_files "$out_dir"
grep -q '"ibr_scene": 1' "$out" || fail "$out has no \"ibr_scene\": 1"

# Paths: all relative, all reaching the inputs from out/FORMAT/sub.
mapfile -t paths < <(grep -E '"(color|depth)": ' "$out" | sed -E 's/^ *"(color|depth)": "([^"]*)".*$/\2/')
[[ ${#paths[@]} -eq 6 ]] || fail "expected 6 color/depth paths in $out, found ${#paths[@]}"
for p in "${paths[@]}"; do
  [[ $p != /* ]] || fail "absolute path in $out: $p"
  [[ $p == ../../../$format/* ]] || fail "path in $out not relative to its folder: $p"
  [[ -f $out_dir/$p ]] || fail "path in $out does not resolve from its folder: $p"
done

# Deterministic bytes.
run_capture "$scratch" "$ibr_scene" -q "${args[@]}" -o "$out_dir/again.json"
expect_rc 0 "$scratch" "second conversion (-q)"
[[ ! -s $scratch/stdout && ! -s $scratch/stderr ]] || { show "$scratch"; fail "-q printed something"; }
cmp -s "$out" "$out_dir/again.json" || fail "two conversions differ: $out $out_dir/again.json"

# --check from another working directory (each tool start costs ~0.2 s, so one run).
check_lines() {
  mapfile -t lines <"$scratch/stdout"
  [[ ${#lines[@]} -eq 3 ]] || { show "$scratch"; fail "--check printed ${#lines[@]} lines, expected 3"; }
  local k
  for k in 0 1 2; do
    [[ ${lines[$k]} =~ ^ref$k\ \ 160x120\ \ (z|range)\ \ valid\ [0-9.]+%\ \ depth\ [0-9.e+-]+\ \.\.\ [0-9.e+-]+\ m$ ]] ||
      { show "$scratch"; fail "unexpected --check line: ${lines[$k]}"; }
  done
  [[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "--check printed on stderr"; }
}
mkdir -p "$scratch/elsewhere"
(cd "$scratch/elsewhere" && run_capture "$scratch" "$ibr_scene" --check "$data/$out" && exit $rc)
rc=$?
expect_rc 0 "$scratch" "--check from another working directory"
check_lines
echo "ok: $format -> $out"
