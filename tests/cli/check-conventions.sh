#!/usr/bin/env bash
# check-conventions.sh CASE BIN...   (run in the fixture folder, after make-synth-fixtures.sh
# and make-edit-fixtures.sh): the options every tool shares (docs/cli.md).
#
#   stats BIN...    each tool (ibr-paste, ibr-layer, ibr-view, ibr-import, ibr-skin, in that
#                   order) with --stats prints exactly one line on stderr, a JSON object
#                   (python3) with a "ms" object of numbers and integer counters; with -q
#                   nothing; with -v one "TOOL: STAGE: N ms" line per stage, the last "write"
#   json IBR_SYNTH IBR_SCENE
#                   ibr-synth --list --json and ibr-scene --check --json print JSON (python3)
#                   with the scenes and components that the text forms print
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -ge 2 ]] || { echo "usage: check-conventions.sh CASE BIN..." >&2; exit 2; }
case=$1
shift
dir=out/conventions-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch
scene=synth/dining/scene.json

# run NAME BIN ARGS...: exit 0, nothing on stdout.
run() {
  local name=$1
  shift
  run_capture "$scratch" "$@"
  expect_rc 0 "$scratch" "$name $*"
  [[ ! -s $scratch/stdout ]] || { show "$scratch" >&2; fail "$name: printed on stdout"; }
}

case $case in
  stats)
    [[ $# -eq 5 ]] || fail "stats needs the five tools"
    names=(ibr-paste ibr-layer ibr-view ibr-import ibr-skin)
    args=("-i edit/copy.json"
          "-i edit/paste.json activate 0"
          "add side --from main"
          "--from synth/teapot/scene.json"
          "--threshold 0.9")
    for k in 0 1 2 3 4; do
      bin=$1
      shift
      name=${names[$k]}
      read -r -a a <<<"${args[$k]}"
      run "$name" "$bin" -s "$scene" "${a[@]}" -o "$dir/$name.json" --stats
      mapfile -t lines <"$scratch/stderr"
      [[ ${#lines[@]} -eq 1 ]] || { show "$scratch" >&2; fail "$name --stats: ${#lines[@]} lines on stderr"; }
      python3 -c '
import json, sys
d = json.loads(sys.argv[1])
assert isinstance(d["ms"], dict) and d["ms"], d
assert all(isinstance(v, (int, float)) for v in d["ms"].values()), d
assert "write" in d["ms"], d
assert all(isinstance(v, (int, float)) for k, v in d.items() if k != "ms"), d
' "${lines[0]}" || fail "$name --stats: not the JSON line: ${lines[0]}"
      run "$name" "$bin" -s "$scene" "${a[@]}" -o "$dir/$name.q.json" -q
      [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "$name -q: printed on stderr"; }
      cmp -- "$dir/$name.q.json" "$dir/$name.json" >&2 || fail "$name -q: another state"
      run "$name" "$bin" -s "$scene" "${a[@]}" -o "$dir/$name.v.json" -v
      mapfile -t lines <"$scratch/stderr"
      ((${#lines[@]} >= 2)) || { show "$scratch" >&2; fail "$name -v: ${#lines[@]} lines"; }
      for l in "${lines[@]}"; do
        [[ $l =~ ^$name:\ [a-z\ ]+:\ [0-9.e+-]+\ ms$ ]] || fail "$name -v: line \"$l\""
      done
      [[ ${lines[-1]} == "$name: write: "* ]] || fail "$name -v: last line ${lines[-1]}"
      run_capture "$scratch" "$bin" -s "$scene" "${a[@]}" -o "$dir/$name.qv.json" -q -v
      expect_rc 2 "$scratch" "$name -q -v"
      [[ ! -e $dir/$name.qv.json ]] || fail "$name -q -v wrote a state"
    done
    ;;
  json)
    [[ $# -eq 2 ]] || fail "json needs IBR_SYNTH IBR_SCENE"
    run_capture "$scratch" "$1" --list
    expect_rc 0 "$scratch" "ibr-synth --list"
    cp -- "$scratch/stdout" "$dir/list.txt"
    run_capture "$scratch" "$1" --list --json
    expect_rc 0 "$scratch" "ibr-synth --list --json"
    python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
text = [l.split(": ") for l in open(sys.argv[2]).read().splitlines()]
assert [s["name"] for s in d] == [t[0] for t in text], d
assert [" ".join(s["objects"]) for s in d] == [t[1] for t in text], d
assert "dining" in [s["name"] for s in d]
' "$scratch/stdout" "$dir/list.txt" || fail "ibr-synth --list --json: not the scenes of --list"
    run_capture "$scratch" "$2" --check "$scene" --json
    expect_rc 0 "$scratch" "ibr-scene --check --json"
    python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert [c["name"] for c in d] == ["ref0", "ref1"], d
for c in d:
    assert (c["width"], c["height"]) == (160, 120), c
    assert 0 < c["valid_fraction"] <= 1 and 0 < c["depth_min"] <= c["depth_max"], c
    assert c["depth_kind"] in ("z", "range") and isinstance(c["units"], str), c
' "$scratch/stdout" || { show "$scratch" >&2; fail "ibr-scene --check --json: not the components"; }
    ;;
  *) fail "unknown case $case" ;;
esac
exit 0
