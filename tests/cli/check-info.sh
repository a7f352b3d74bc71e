#!/usr/bin/env bash
# check-info.sh IBR_INFO MODE   (run in the fixture folder; MODE = text | json | sheet |
# state_text | state_json | state_sheet)
#
# ibr-info on the analytic native scene (native/scene.json, 3 components of 160x120):
#   text   the summary: a scene line, one line per component and the extent (points, min,
#          max, centroid; the analytic scene lies within 10 units of the origin);
#   json   --json: a JSON object with the expected keys (checked by grep; by jq or python3
#          too when one is installed);
#   sheet  --sheet: a PNG (and an EXR) contact sheet of the expected size, written
#          atomically (no temporary file left), the summary still printed.
# ibr-info -i on edit states of synth/dining (2 components of 160x120; after
# make-synth-fixtures.sh and make-edit-fixtures.sh):
#   state_text   the scene summary and extent (of each layer too), then the state's: a "state:" line, the layers (layer0,
#                plates) with their sublayers' on-pixels, the clipboard; -i - the same
#   state_json   --json: the summary with a "state" member (layers, on_pixels, clipboard)
#   state_sheet  --sheet --thumb 32: the mask sheet, a column per component and a row per
#                layer plus one for a non-empty clipboard, cells of 32 plus 4-px gaps:
#                edit/paste.json (2 layers + clipboard) 76x112, edit/cut.json 76x76, cut.json
#                without its clipboard 76x40; the summary still printed
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-info.sh IBR_INFO text|json|sheet|state_text|state_json|state_sheet" >&2; exit 2; }
ibr_info=$1
mode=$2
scene=native/scene.json
new_scratch

check_text() {
  mapfile -t lines <"$scratch/stdout"
  [[ ${#lines[@]} -ge 5 ]] || { show "$scratch"; fail "expected 5 lines, got ${#lines[@]}"; }
  [[ ${lines[0]} == "scene \"analytic\" ($scene), units m, 3 components" ]] ||
    { show "$scratch"; fail "unexpected first line: ${lines[0]}"; }
  local k
  for k in 0 1 2; do
    [[ ${lines[$((k + 1))]} =~ ^\ \ $k\ ref$k\ \ 160x120\ \ depth\ (z|range)\ x\ 1\ \ eye\ \(.*\)\ \ axis\ \(.*\)\ \ fov\ 55\.00\ deg\ \ ref$k\.png\ \+\ ref$k\.exr$ ]] ||
      { show "$scratch"; fail "unexpected component line: ${lines[$((k + 1))]}"; }
  done
  local n='-?[0-9]\.?[0-9]*(e-?[0-9]+)?' v
  v="\($n, $n, $n\)"
  [[ ${lines[4]} =~ ^extent:\ [1-9][0-9]*\ points,\ min\ $v,\ max\ $v,\ centroid\ $v$ ]] ||
    { show "$scratch"; fail "unexpected extent line: ${lines[4]}"; }
  [[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "printed on stderr"; }
}

# png_size FILE: "W H" from the IHDR chunk, after checking the PNG signature.
png_size() {
  local sig
  sig=$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')
  [[ $sig == 89504e470d0a1a0a ]] || fail "$1 is not a PNG (signature $sig)"
  local b
  read -r -a b < <(od -An -tu1 -j16 -N8 "$1" | tr -s ' \n' ' ')
  echo $(((b[0] << 24) | (b[1] << 16) | (b[2] << 8) | b[3])) $(((b[4] << 24) | (b[5] << 16) | (b[6] << 8) | b[7]))
}

case $mode in
  text)
    run_capture "$scratch" "$ibr_info" --scene "$scene"
    expect_rc 0 "$scratch" "ibr-info --scene"
    check_text
    ;;
  json)
    run_capture "$scratch" "$ibr_info" -s "$scene" --json
    expect_rc 0 "$scratch" "ibr-info --json"
    [[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "printed on stderr"; }
    j=$scratch/stdout
    [[ $(head -c 1 "$j") == "{" && $(grep -v '^[[:space:]]*$' "$j" | tail -n 1) == "}" ]] ||
      { show "$scratch"; fail "not a JSON object"; }
    for key in '"name": "analytic"' '"units": "m"' "\"manifest\": \"$scene\"" '"components": \['; do
      grep -Eq -- "$key" "$j" || { show "$scratch"; fail "no $key"; }
    done
    for key in '"width": 160' '"height": 120' '"depth_scale": ' '"depth_kind": "(z|range)"' \
      '"eyep": \[' '"P": \[' '"axis": \[' '"fov_x_deg": ' '"color": "ref[0-2]\.png"' \
      '"depth": "ref[0-2]\.exr"'; do
      n=$(grep -Ec -- "$key" "$j")
      [[ $n -eq 3 ]] || { show "$scratch"; fail "$key appears $n times, expected 3"; }
    done
    # Balanced brackets (a cheap structural check; no string here holds a bracket).
    [[ $(tr -cd '{' <"$j" | wc -c) -eq $(tr -cd '}' <"$j" | wc -c) &&
       $(tr -cd '[' <"$j" | wc -c) -eq $(tr -cd ']' <"$j" | wc -c) ]] || fail "unbalanced JSON"
    if command -v jq >/dev/null 2>&1; then
      jq -e '.components | length == 3' "$j" >/dev/null || fail "jq: not valid JSON or not 3 components"
    elif command -v python3 >/dev/null 2>&1; then
      python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["components"]) == 3' "$j" ||
        fail "python3: not valid JSON or not 3 components"
    fi
    ;;
  sheet)
    dir=out/info
    rm -rf -- "$dir"
    mkdir -p -- "$dir"
    run_capture "$scratch" "$ibr_info" -s "$scene" --sheet "$dir/sheet.png"
    expect_rc 0 "$scratch" "ibr-info --sheet"
    check_text
    [[ -s $dir/sheet.png ]] || fail "$dir/sheet.png not written"
    # 3 cells of 256 + 4-pixel gaps: 2 per row, 2 rows.
    [[ $(png_size "$dir/sheet.png") == "524 524" ]] || fail "sheet.png is $(png_size "$dir/sheet.png"), expected 524 524"
    run_capture "$scratch" "$ibr_info" -s "$scene" --sheet "$dir/sheet.exr" --thumb 16 --json
    expect_rc 0 "$scratch" "ibr-info --sheet x.exr --thumb 16 --json"
    grep -q '"components"' "$scratch/stdout" || fail "--sheet --json: no JSON summary"
    [[ $(head -c 4 "$dir/sheet.exr" | od -An -tx1 | tr -d ' \n') == 762f3101 ]] || fail "sheet.exr is not an OpenEXR file"
    no_temp_files "$dir"
    ;;
  state_text)
    dscene=synth/dining/scene.json
    run_capture "$scratch" "$ibr_info" -s "$dscene" -i edit/paste.json
    expect_rc 0 "$scratch" "ibr-info -i edit/paste.json"
    [[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "printed on stderr"; }
    mapfile -t lines <"$scratch/stdout"
    [[ ${#lines[@]} -eq 13 ]] || { show "$scratch"; fail "-i: ${#lines[@]} lines, expected 3 of the scene, 3 of the extent and 7 of the state"; }
    [[ ${lines[0]} == "scene \"dining\" ($dscene), units m, 2 components" ]] || { show "$scratch"; fail "-i: first line ${lines[0]}"; }
    [[ ${lines[3]} == "extent: "* && ${lines[4]} == "  layer layer0: "* && ${lines[5]} == "  layer plates: "* ]] ||
      { show "$scratch"; fail "-i: not the extent of the scene and of each layer"; }
    [[ ${lines[6]} == 'state: 2 layers, active 1; view "main" of 1' ]] || { show "$scratch"; fail "-i: no state: line"; }
    [[ ${lines[7]} == "  0 layer0" && ${lines[9]} == "  1 plates" && ${lines[11]} == "  clipboard (from layer 0):" ]] ||
      { show "$scratch"; fail "-i: not the layers layer0, plates and the clipboard"; }
    for k in 8 10 12; do
      [[ ${lines[k]} =~ ^\ \ \ \ sublayer\ 0:\ ref0\ [0-9]+\ ref1\ [0-9]+$ ]] || { show "$scratch"; fail "-i: not a sublayer line: ${lines[k]}"; }
    done
    cp -- "$scratch/stdout" "$scratch/file.txt"
    "$ibr_info" -s "$dscene" -i - <edit/paste.json >"$scratch/stdin.txt" 2>"$scratch/stderr" ||
      fail "ibr-info -i - <edit/paste.json failed: $(<"$scratch/stderr")"
    [[ ! -s $scratch/stderr ]] || fail "ibr-info -i -: printed on stderr: $(<"$scratch/stderr")"
    cmp -- "$scratch/stdin.txt" "$scratch/file.txt" >&2 || fail "-i - vs -i FILE"
    ;;
  state_json)
    run_capture "$scratch" "$ibr_info" -s synth/dining/scene.json -i edit/paste.json --json
    expect_rc 0 "$scratch" "ibr-info -i edit/paste.json --json"
    [[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "printed on stderr"; }
    j=$scratch/stdout
    [[ $(head -c 1 "$j") == "{" && $(grep -v '^[[:space:]]*$' "$j" | tail -n 1) == "}" ]] ||
      { show "$scratch"; fail "not a JSON object"; }
    for key in '^  "state": \{$' '^  "name": "dining",$' '^    "active_layer": 1,$' '^    "clipboard": \{$'; do
      [[ $(grep -Ec -- "$key" "$j") -eq 1 ]] || { show "$scratch"; fail "--json -i: not one $key"; }
    done
    [[ $(grep -c '"on_pixels": {' "$j") -eq 3 ]] || fail "--json -i: not 3 sublayers with on_pixels (2 layers, the clipboard)"
    # The extent: per component and per layer; the two layers split the pixels, so the
    # components' points add up to the layers', and each layer's box lies in the union of the
    # components' boxes (nothing moved).
    python3 - "$j" <<'PY' || fail "--json -i: extent"
import json, sys
d = json.load(open(sys.argv[1]))
assert [l["name"] for l in d["state"]["layers"]] == ["layer0", "plates"]
e = d["extent"]
assert [c["name"] for c in e["components"]] == ["ref0", "ref1"], e
assert [l["name"] for l in e["layers"]] == ["layer0", "plates"], e
assert all(x["points"] > 0 for x in e["components"] + e["layers"]), e
assert sum(c["points"] for c in e["components"]) == sum(l["points"] for l in e["layers"])
lo = [min(c["min"][k] for c in e["components"]) for k in range(3)]
hi = [max(c["max"][k] for c in e["components"]) for k in range(3)]
for l in e["layers"]:
    for k in range(3):
        assert lo[k] <= l["min"][k] <= l["centroid"][k] <= l["max"][k] <= hi[k], (l, lo, hi)
PY
    [[ $(tr -cd '{' <"$j" | wc -c) -eq $(tr -cd '}' <"$j" | wc -c) &&
       $(tr -cd '[' <"$j" | wc -c) -eq $(tr -cd ']' <"$j" | wc -c) ]] || fail "unbalanced JSON"
    ;;
  state_sheet)
    dir=out/info-state
    rm -rf -- "$dir"
    mkdir -p -- "$dir"
    sed '/^  "clipboard": {$/,/^  },$/c\  "clipboard": null,' edit/cut.json >"$dir/no_clipboard.json"
    grep -q '^  "clipboard": null,$' "$dir/no_clipboard.json" || fail "no_clipboard.json: the edit did not apply"
    # STATE ROWS: 2 components a row, cells of 32 + 4-px gaps.
    for spec in edit/paste.json:3 edit/cut.json:2 "$dir/no_clipboard.json:1"; do
      state=${spec%:*} rows=${spec##*:}
      rm -f -- "$dir/sheet.png"
      run_capture "$scratch" "$ibr_info" -s synth/dining/scene.json -i "$state" --sheet "$dir/sheet.png" --thumb 32
      expect_rc 0 "$scratch" "ibr-info -i $state --sheet"
      [[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "printed on stderr"; }
      grep -q '^state: ' "$scratch/stdout" || { show "$scratch"; fail "-i $state --sheet: no state summary"; }
      want="$((2 * 36 + 4)) $((rows * 36 + 4))"
      [[ $(png_size "$dir/sheet.png") == "$want" ]] ||
        fail "-i $state --sheet --thumb 32: $(png_size "$dir/sheet.png"), expected $want ($rows rows)"
    done
    no_temp_files "$dir"
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "ok: ibr-info $mode"
