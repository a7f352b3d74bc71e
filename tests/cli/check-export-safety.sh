#!/usr/bin/env bash
# check-export-safety.sh BIN_DIR CASE   (run in the fixture folder; BIN_DIR holds the ibr tools)
#
# ibr-export never deletes what is not an earlier export, and publishes one export whole:
#   targets     --force -o . / .. / ./ / the root / the folder holding the scene / the folder
#               holding the state (-i) / an ancestor of the working folder: each refused
#               with exit 1 and one error line, and every file of the working folder, the
#               scene and the state is still there with the same bytes
#   concurrent  two exports with --force to one -o at once, different states, 4 rounds: each
#               round leaves one export whole (every file transforms.json names exists, and
#               the images are all of one state, byte for byte as that state's export alone),
#               and no temporary folder beside it
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 2 ]] || { echo "usage: check-export-safety.sh BIN_DIR targets|concurrent" >&2; exit 2; }
bin=$1
case=$2
new_scratch
base=$PWD
cd "$scratch" || fail "cannot enter $scratch"
run_capture "$scratch" "$bin/ibr-synth" dining -o "$scratch/user/scene" --views 3 --size 64x48 -q
expect_rc 0 "$scratch" "ibr-synth"
mkdir -p user/state
run_capture "$scratch" "$bin/ibr-cut" -s user/scene/scene.json --box 10,10,30,30 \
  -o user/state/cut.json
expect_rc 0 "$scratch" "ibr-cut"
touch user/keep.txt
snapshot() { (cd "$scratch/user" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }

case $case in
  targets)
    before=$(snapshot)
    cd user || fail "cannot enter user"
    # (name of the case, -o, the expected message)
    cases=(
      "dot|.|\.: is the current folder or holds it"
      "dotslash|./|\./: is the current folder or holds it"
      "parent|..|\.\.: is the current folder or holds it"
      "ancestor|$scratch|: is the current folder or holds it"
      "root|/|/: is the root folder"
      "scene|scene|scene: holds the input scene/scene\.json"
      "state|state|state: holds the input state/cut\.json"
    )
    for c in "${cases[@]}"; do
      IFS='|' read -r name target message <<<"$c"
      for format in nerfstudio colmap scene; do
        run_capture "$scratch" "$bin/ibr-export" -s scene/scene.json -i state/cut.json \
          --format "$format" --force -o "$target"
        expect_rc 1 "$scratch" "$name ($format)"
        [[ $(wc -l <"$scratch/stderr") -eq 1 && $(<"$scratch/stderr") =~ ^ibr-export:\ error:\ .*$message ]] ||
          { show "$scratch" >&2; fail "$name ($format): expected one line matching '$message'"; }
        [[ "$(snapshot)" == "$before" ]] || fail "$name ($format): the working folder changed"
      done
    done
    ;;
  concurrent)
    cd user || fail "cannot enter user"
    for s in a b; do
      state=()
      [[ $s == b ]] && state=(-i state/cut.json)
      run_capture "$scratch" "$bin/ibr-export" -s scene/scene.json "${state[@]}" \
        --format nerfstudio -q -o "ref-$s"
      expect_rc 0 "$scratch" "export of state $s"
    done
    cmp -s ref-a/images/ref0.png ref-b/images/ref0.png && fail "the two states' exports are alike"
    for round in 1 2 3 4; do
      "$bin/ibr-export" -s scene/scene.json --format nerfstudio --force -q -o out 2>"$scratch/a.err" &
      pa=$!
      "$bin/ibr-export" -s scene/scene.json -i state/cut.json --format nerfstudio --force -q \
        -o out 2>"$scratch/b.err" &
      pb=$!
      wait $pa; ra=$?
      wait $pb; rb=$?
      # Each either published or failed with one clear line; at least one published.
      for r in "a $ra" "b $rb"; do
        read -r who code <<<"$r"
        if [[ $code -ne 0 ]]; then
          [[ $(wc -l <"$scratch/$who.err") -eq 1 ]] && grep -q '^ibr-export: error: ' "$scratch/$who.err" ||
            fail "round $round: export $who exit $code without one error line: $(<"$scratch/$who.err")"
        fi
      done
      [[ $ra -eq 0 || $rb -eq 0 ]] || fail "round $round: neither export published"
      [[ -s out/transforms.json ]] || fail "round $round: no transforms.json"
      while read -r f; do
        [[ -e out/$f ]] || fail "round $round: transforms.json names $f, which is missing"
      done < <(grep -o '"\(file_path\|depth_file_path\|mask_path\)": *"[^"]*"' out/transforms.json |
        sed 's/.*: *"\(.*\)"/\1/')
      whole=
      for s in a b; do
        diff -r -q "ref-$s" out >/dev/null && whole=$s
      done
      [[ -n $whole ]] || fail "round $round: out is not one export whole: $(diff -r -q ref-a out | head -3)"
      shopt -s nullglob
      temps=(.out.tmp-export-*)
      shopt -u nullglob
      [[ ${#temps[@]} -eq 0 ]] || fail "round $round: temporary folders left: ${temps[*]}"
    done
    ;;
  *) fail "unknown case $case" ;;
esac
cd "$base" || true
