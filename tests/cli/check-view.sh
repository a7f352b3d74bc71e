#!/usr/bin/env bash
# check-view.sh IBR_VIEW IBR_RENDER CASE   (run in the fixture folder, after
# make-synth-fixtures.sh and make-edit-fixtures.sh; the scene is synth/dining, its initial
# display view "main" is ref0's camera, 160x120, eye (0, 1.75, 1.85), x axis the world's)
#
# ibr-view cases (ctest cli.view.CASE):
#   manage   add side --from main copies main's camera (main stays active); list prints both
#            views, main marked active; add --camera of an 80x60 camera file adds its size;
#            activate side changes only "active_view"; removing the active view makes the
#            first one active; removing the added views gives the initial views back
#   moves    pan, dolly, spin, twist, orbit (default pivot and --pivot), look-at of --view
#            side change side's camera, never main's: pan and dolly move the eye, not P
#            (pan 0.1,0.2 moves it by 0.1 along x), spin, twist and look-at change P, orbit
#            both; the two orbits differ; reset brings side back to main's camera
#   reset    pan (of the active view, main) then reset: the views of the initial state
#            (edit/copy.json's, which a cut does not change)
#   anywhere -o, -i, --view after the subcommand give the bytes of before it; --view 1,
#            activate 1 and remove 0 address the views by index
#   list_json list --json is JSON (python3): names, indices, sizes, eye, the active one
#   path     path orbit --frames 8: nerfstudio keys (camera_path of 8, camera_to_world 16
#            numbers, fov, aspect, render_width 160, fps, seconds), the first frame main's
#            pose; --degrees 90 --elevation 10 --pivot gives other poses; interpolate
#            main,side --frames 5 starts at main and ends at side; references has one frame
#            per reference; path with --fps 30 writes fps 30; the state file is not written;
#            the orbit keeps every eye at main's height (it turns about the scene's up, the
#            direction across the references' x axes: y in dining), --elevation 15 raises every eye above it,
#            --up 0,0,1 turns about z instead, --sweep -20,20 --frames 5 has main in its middle
#   render   ibr-render --view side of a copy of main renders like main; after orbiting
#            side, --view side differs and main (the active view) still renders as before;
#            with side active, ibr-render without --view renders side
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 3 ]] || { echo "usage: check-view.sh IBR_VIEW IBR_RENDER CASE" >&2; exit 2; }
ibr_view=$1
ibr_render=$2
case=$3
scene=synth/dining/scene.json
initial=edit/initial.png  # the render of the initial state's main view
dir=out/view-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

# tool NAME ARGS...: runs NAME (view | render) -s SCENE ARGS...; exit 0, nothing on stderr
# and, but for the list subcommand, nothing on stdout (kept in $scratch/stdout).
tool() {
  local name=$1 bin=$ibr_view
  shift
  [[ $name == render ]] && bin=$ibr_render
  run_capture "$scratch" "$bin" -s "$scene" "$@"
  expect_rc 0 "$scratch" "ibr-$name $*"
  [[ " $* " == *" list "* || ! -s $scratch/stdout ]] || { show "$scratch" >&2; fail "ibr-$name $*: printed on stdout"; }
  [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "ibr-$name $*: printed on stderr"; }
}
view() { tool view "$@"; }
render() { tool render "$@"; }
same() {  # FILE FILE WHAT: byte-identical
  cmp -- "$1" "$2" >&2 || fail "$3: $1 and $2 differ"
}
differ() {  # FILE FILE WHAT
  if cmp -s -- "$1" "$2"; then fail "$3: $1 and $2 are the same"; fi
}
# views_are FILE NAME...: the state's display views are NAME..., in order.
views_are() {
  local f=$1 got
  shift
  got=$(state_compact "$f" views | grep -o '},"name":"[^"]*"}' | sed 's/^},"name":"//; s/"}$//' | tr '\n' ' ')
  [[ $got == "$* " ]] || fail "$f: views $got, expected $*"
}
camera() {  # FILE VIEW: the view's camera (state_camera), which must exist
  local c
  c=$(state_camera "$1" "$2")
  [[ -n $c ]] || fail "$1: no display view $2"
  echo "$c"
}

case $case in
  manage)
    view -o "$dir/a.json" add side --from main
    views_are "$dir/a.json" main side
    [[ $(state_top "$dir/a.json" active_view) == '"main"' ]] || fail "add: active_view $(state_top "$dir/a.json" active_view)"
    [[ $(state_camera "$dir/a.json" side) == "$(state_camera "$dir/a.json" main)" && -n $(state_camera "$dir/a.json" side) ]] ||
      fail "add side --from main: side's camera is not main's"
    view -i "$dir/a.json" list
    [[ $(<"$scratch/stdout") == $'main  160x120  eye (0, 1.75, 1.85)  (active)\nside  160x120  eye (0, 1.75, 1.85)' ]] ||
      { show "$scratch" >&2; fail "list after add side"; }
    sed 's/"width": 160/"width": 80/; s/"height": 120/"height": 60/' synth/cam/ok.json >"$dir/small_cam.json"
    view -i "$dir/a.json" -o "$dir/b.json" add small --camera "$dir/small_cam.json"
    views_are "$dir/b.json" main side small
    [[ $(camera "$dir/b.json" small) == *'"eyep":[0.3,1.7,1.9],"height":60,"width":80}' ]] ||
      fail "add --camera: $(camera "$dir/b.json" small)"
    view -i "$dir/b.json" -o "$dir/c.json" activate side
    [[ $(<"$dir/c.json") == "$(sed 's/^  "active_view": "main",$/  "active_view": "side",/' "$dir/b.json")" ]] ||
      fail "activate side: not \"active_view\": \"side\" (and nothing else changed)"
    view -i "$dir/c.json" -o "$dir/d.json" remove side
    views_are "$dir/d.json" main small
    [[ $(state_top "$dir/d.json" active_view) == '"main"' ]] ||
      fail "remove the active view: active_view $(state_top "$dir/d.json" active_view), expected the first, main"
    view -i "$dir/d.json" -o "$dir/e.json" remove small
    [[ $(state_section "$dir/e.json" views) == "$(state_section edit/copy.json views)" ]] ||
      fail "add and remove views: not the initial views"
    no_temp_files "$dir"
    ;;
  moves)
    view -o "$dir/a.json" add side --from main
    main=$(camera "$dir/a.json" main)
    # move NAME ARGS...: ibr-view --view side ARGS into NAME.json; main unchanged, side moved;
    # $cam = side's camera.
    move() {
      local name=$1
      shift
      view -i "$dir/a.json" --view side -o "$dir/$name.json" "$@"
      [[ $(camera "$dir/$name.json" main) == "$main" ]] || fail "$*: main's camera changed"
      cam=$(camera "$dir/$name.json" side)
      [[ -n $cam ]] || fail "$*: no view side in $dir/$name.json"
      [[ $cam != "$main" ]] || fail "$*: side's camera did not change"
    }
    eye_moved() { [[ $(camera_eyep "$cam") != "$(camera_eyep "$main")" ]] || fail "$1: the eye did not move"; }
    p_kept() { [[ $(camera_P "$cam") == "$(camera_P "$main")" ]] || fail "$1: P changed"; }
    p_changed() { [[ $(camera_P "$cam") != "$(camera_P "$main")" ]] || fail "$1: P did not change"; }
    move pan pan 0.1,0.2
    eye_moved pan
    p_kept pan
    [[ $(camera_eyep "$cam") == '[0.1,'* ]] || fail "pan 0.1,0.2: eye $(camera_eyep "$cam"), expected x = 0.1"
    move dolly dolly 0.3
    eye_moved dolly
    p_kept dolly
    move spin spin 10
    p_changed spin
    move twist twist 5
    p_changed twist
    move lookat look-at 0,0.7,0
    p_changed look-at
    move orbit orbit 30,5
    eye_moved orbit
    p_changed orbit
    orbit=$cam
    move orbit_pivot orbit 30,5 --pivot 0,0.7,0
    eye_moved "orbit --pivot"
    p_changed "orbit --pivot"
    [[ $cam != "$orbit" ]] || fail "orbit 30,5 about 0,0.7,0 and about the view's center give the same camera"
    view -i "$dir/orbit.json" --view side -o "$dir/reset.json" reset
    [[ $(camera "$dir/reset.json" side) == "$main" ]] || fail "orbit, reset: side's camera is not main's (ref0's)"
    ;;
  reset)
    view -i edit/copy.json -o "$dir/pan.json" pan 0.1,0.2
    [[ $(state_section "$dir/pan.json" views) != "$(state_section edit/copy.json views)" ]] || fail "pan: the active view did not move"
    view -i "$dir/pan.json" -o "$dir/reset.json" reset
    [[ $(state_section "$dir/reset.json" views) == "$(state_section edit/copy.json views)" ]] ||
      fail "pan, reset: not the initial views"
    same "$dir/reset.json" edit/copy.json "pan, reset"
    ;;
  render)
    view -o "$dir/a.json" add side --from main
    render -i "$dir/a.json" --view side -o "$dir/copy.png"
    same "$dir/copy.png" "$initial" "--view side (a copy of main) vs main"
    view -i "$dir/a.json" --view side -o "$dir/o.json" orbit 30,5
    render -i "$dir/o.json" --view side -o "$dir/side.png"
    differ "$dir/side.png" "$initial" "--view side after orbit 30,5"
    [[ $(png_info "$dir/side.png") == "160 120 8 6" ]] || fail "side.png: $(png_info "$dir/side.png")"
    render -i "$dir/o.json" -o "$dir/main.png"
    same "$dir/main.png" "$initial" "main after orbiting side"
    view -i "$dir/o.json" -o "$dir/active.json" activate side
    render -i "$dir/active.json" -o "$dir/active.png"
    same "$dir/active.png" "$dir/side.png" "side active, no --view vs --view side"
    ;;
  anywhere)
    # The tool's own options after the subcommand; views by index.
    view -o "$dir/before.json" add side --from main
    view add side --from main -o "$dir/after.json"
    same "$dir/after.json" "$dir/before.json" "-o after add"
    view -i "$dir/before.json" -o "$dir/name.json" --view side pan 0.1,0.2
    view pan 0.1,0.2 -i "$dir/before.json" --view 1 -o "$dir/index.json"
    same "$dir/index.json" "$dir/name.json" "pan of --view 1 vs --view side"
    view -i "$dir/before.json" -o "$dir/act_name.json" activate side
    view -i "$dir/before.json" -o "$dir/act_index.json" activate 1
    same "$dir/act_index.json" "$dir/act_name.json" "activate 1 vs activate side"
    view -i "$dir/before.json" -o "$dir/rm_index.json" remove 0
    views_are "$dir/rm_index.json" side
    ;;
  path)
    out=out/view-path
    rm -rf -- "$out"
    mkdir -p -- "$out"
    run_ok "path orbit" "$ibr_view" -s "$scene" -o "$out/orbit.json" path orbit --frames 8
    python3 - "$out/orbit.json" <<'PY' || fail "path orbit: not the camera_path.json expected"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["camera_type"] == "perspective" and d["render_width"] == 160 and d["render_height"] == 120, d
assert d["fps"] == 24 and abs(d["seconds"] - 8 / 24) < 1e-12, d
p = d["camera_path"]
assert len(p) == 8 and all(len(f["camera_to_world"]) == 16 for f in p), p
assert all(0 < f["fov"] < 180 and abs(f["aspect"] - 160 / 120) < 1e-12 for f in p)
m = p[0]["camera_to_world"]
# main: eye (0, 1.75, 1.85), its x axis the world's x
assert abs(m[3]) < 1e-9 and abs(m[7] - 1.75) < 1e-9 and abs(m[11] - 1.85) < 1e-9, m
assert abs(m[0] - 1) < 1e-9, m
assert len({tuple(round(v, 9) for v in f["camera_to_world"]) for f in p}) == 8
# about the scene's up: every eye at main's height (dining's references are upright: their
# x axes are horizontal, so up is +y)
assert all(abs(f["camera_to_world"][7] - 1.75) < 1e-6 for f in p), [f["camera_to_world"][7] for f in p]
PY
    run_ok "path orbit --up 0,1,0 --elevation 15" "$ibr_view" -s "$scene" -o "$out/up.json" \
      path orbit --frames 8 --up 0,1,0 --elevation 15
    run_ok "path orbit --up 0,0,1" "$ibr_view" -s "$scene" -o "$out/z.json" \
      path orbit --frames 8 --up 0,0,1
    run_ok "path orbit --sweep" "$ibr_view" -s "$scene" -o "$out/sweep.json" \
      path orbit --frames 5 --sweep -20,20
    python3 - "$out/up.json" "$out/z.json" "$out/sweep.json" "$out/orbit.json" <<'PY' || fail "path orbit --up/--elevation/--sweep"
import json, sys
up, z, sw, o = (json.load(open(a))["camera_path"] for a in sys.argv[1:])
ys = [f["camera_to_world"][7] for f in up]
assert all(abs(y - ys[0]) < 1e-9 for y in ys) and ys[0] > 1.75 + 0.1, ys  # raised, level
zs = [f["camera_to_world"][11] for f in z]
assert all(abs(v - 1.85) < 1e-9 for v in zs), zs  # about z: z stays
close = lambda a, b: all(abs(x - y) < 1e-9 for x, y in zip(a, b))
assert len(sw) == 5 and close(sw[2]["camera_to_world"], o[0]["camera_to_world"])
assert not close(sw[0]["camera_to_world"], sw[4]["camera_to_world"])
PY
    run_ok "path orbit --degrees --elevation --pivot" "$ibr_view" -s "$scene" \
      -o "$out/orbit2.json" path orbit --frames 8 --degrees 90 --elevation 10 --pivot 0,0.8,0
    cmp -s -- "$out/orbit.json" "$out/orbit2.json" && fail "--degrees/--elevation/--pivot changed nothing"
    run_ok "add side" "$ibr_view" -s "$scene" -o "$out/s.json" add side --from main
    run_ok "orbit side" "$ibr_view" -s "$scene" -i "$out/s.json" -o "$out/s.json" --view side \
      orbit 40,5
    run_ok "path interpolate" "$ibr_view" -s "$scene" -i "$out/s.json" -o "$out/interp.json" \
      path --fps 30 interpolate main,side --frames 5
    run_ok "path orbit of side" "$ibr_view" -s "$scene" -i "$out/s.json" -o "$out/side.json" \
      --view side path orbit --frames 1
    python3 - "$out/interp.json" "$out/orbit.json" "$out/side.json" <<'PY' || fail "path interpolate: does not run from main to side"
import json, sys
d, o, s = (json.load(open(a)) for a in sys.argv[1:])
p = d["camera_path"]
assert len(p) == 5 and d["fps"] == 30, d
close = lambda a, b: all(abs(x - y) < 1e-9 for x, y in zip(a, b))
assert close(p[0]["camera_to_world"], o["camera_path"][0]["camera_to_world"])
assert close(p[-1]["camera_to_world"], s["camera_path"][0]["camera_to_world"])
PY
    run_ok "path references" "$ibr_view" -s "$scene" -o "$out/refs.json" path references
    n=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['camera_path']))" "$out/refs.json")
    m=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['components']))" "$scene")
    [[ $n == "$m" ]] || fail "path references: $n frames for $m references"
    ;;
  list_json)
    view -o "$dir/a.json" add side --from main
    view -i "$dir/a.json" -o "$dir/b.json" activate side
    view -i "$dir/b.json" list --json
    python3 -c '
import json, sys
v = json.load(sys.stdin)
assert [x["name"] for x in v] == ["main", "side"], v
assert [x["index"] for x in v] == [0, 1] and [x["active"] for x in v] == [False, True], v
assert (v[0]["width"], v[0]["height"]) == (160, 120), v
assert all(abs(a - b) < 1e-9 for a, b in zip(v[0]["eye"], [0, 1.75, 1.85])), v
' <"$scratch/stdout" || { show "$scratch" >&2; fail "list --json: not the expected JSON"; }
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: $case"
