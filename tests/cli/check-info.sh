#!/usr/bin/env bash
# check-info.sh IBR_INFO MODE   (run in the fixture folder; MODE = text | json | sheet)
#
# ibr-info on the analytic native scene (native/scene.json, 3 components of 160x120):
#   text   the summary: a scene line and one line per component;
#   json   --json: a JSON object with the expected keys (checked by grep; by jq or python3
#          too when one is installed);
#   sheet  --sheet: a PNG (and an EXR) contact sheet of the expected size, written
#          atomically (no temporary file left), the summary still printed.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-info.sh IBR_INFO text|json|sheet" >&2; exit 2; }
ibr_info=$1
mode=$2
scene=native/scene.json
new_scratch

check_text() {
  mapfile -t lines <"$scratch/stdout"
  [[ ${#lines[@]} -eq 4 ]] || { show "$scratch"; fail "expected 4 lines, got ${#lines[@]}"; }
  [[ ${lines[0]} == "scene \"analytic\" ($scene), units m, 3 components" ]] ||
    { show "$scratch"; fail "unexpected first line: ${lines[0]}"; }
  local k
  for k in 0 1 2; do
    [[ ${lines[$((k + 1))]} =~ ^\ \ $k\ ref$k\ \ 160x120\ \ depth\ (z|range)\ x\ 1\ \ eye\ \(.*\)\ \ axis\ \(.*\)\ \ fov\ 55\.00\ deg\ \ ref$k\.png\ \+\ ref$k\.exr$ ]] ||
      { show "$scratch"; fail "unexpected component line: ${lines[$((k + 1))]}"; }
  done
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
  *) fail "unknown mode $mode" ;;
esac
echo "ok: ibr-info $mode"
