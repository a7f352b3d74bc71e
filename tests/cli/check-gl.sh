#!/usr/bin/env bash
# check-gl.sh CASE TOOL... (run in the fixture folder, after make-synth-fixtures.sh; the
# scene is synth/dining): the OpenGL backends, osmesa and egl (lib/gl/context.hpp).
#
#   info IBR_INFO          ibr-info --gl BACKEND (and IBR_GL=BACKEND ibr-info --gl) prints
#                          "backend: BACKEND", "renderer: ...", "version: 4.5 (Core Profile) ..."
#                          and exits 0; --json prints the same as a JSON object; plain --gl is
#                          auto, which is osmesa where OSMesa loads
#   render IBR_RENDER M    ibr-render --mode M: --gl egl, IBR_GL=egl, --gl egl over a bad
#                          IBR_GL and --gl auto give the same bytes as --gl osmesa (PNG and EXR
#                          with every AOV; the EXR's time stamp masked)
#   synth IBR_SYNTH IBR_INFO   ibr-synth --gl egl writes the same references as --gl osmesa
#
# Where EGL renders on a GPU rather than llvmpipe (EGL_EXT_platform_device), the bytes differ
# by design: the comparisons are skipped, with a note.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -ge 2 ]] || { echo "usage: check-gl.sh CASE TOOL..." >&2; exit 2; }
case=$1
shift
dir=out/gl-$case${2:+-$2}
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch
scene=synth/dining/scene.json
cam=synth/cam/ok.json

# ok WHAT COMMAND...: runs COMMAND (captured in $scratch); exit 0 and nothing on stderr.
ok() {
  local what=$1
  shift
  run_capture "$scratch" "$@"
  expect_rc 0 "$scratch" "$what"
  [[ ! -s $scratch/stderr ]] || { show "$scratch" >&2; fail "$what: printed on stderr"; }
}
# egl_is_llvmpipe IBR_INFO: whether EGL renders with llvmpipe here (as OSMesa does).
egl_is_llvmpipe() {
  "$1" --gl egl 2>/dev/null | grep -q '^renderer: llvmpipe'
}
# same A B: the files are byte-identical (EXR: the header's time stamp masked).
same() {
  if [[ $1 == *.exr ]]; then
    exr_mask_date "$1" "$scratch/a.masked"
    exr_mask_date "$2" "$scratch/b.masked"
    cmp -s -- "$scratch/a.masked" "$scratch/b.masked" || fail "$2 differs from $1"
  else
    cmp -s -- "$1" "$2" || fail "$2 differs from $1"
  fi
}

case $case in
  info)
    ibr_info=$1
    for b in osmesa egl; do
      ok "ibr-info --gl $b" "$ibr_info" --gl "$b"
      mapfile -t lines <"$scratch/stdout"
      [[ ${#lines[@]} -eq 3 ]] || { show "$scratch" >&2; fail "--gl $b: ${#lines[@]} lines, expected 3"; }
      [[ ${lines[0]} == "backend: $b" ]] || fail "--gl $b: first line '${lines[0]}'"
      [[ ${lines[1]} =~ ^renderer:\ .+ ]] || fail "--gl $b: second line '${lines[1]}'"
      [[ ${lines[2]} =~ ^version:\ 4\.5\ \(Core\ Profile\) ]] || fail "--gl $b: third line '${lines[2]}'"
      cp -- "$scratch/stdout" "$dir/$b.txt"
      ok "IBR_GL=$b ibr-info --gl" env IBR_GL="$b" "$ibr_info" --gl
      cmp -s -- "$scratch/stdout" "$dir/$b.txt" || fail "IBR_GL=$b ibr-info --gl differs from --gl $b"
      ok "ibr-info --gl $b --json" "$ibr_info" --gl "$b" --json
      grep -q "^{" "$scratch/stdout" || fail "--gl $b --json: not a JSON object"
      for key in backend renderer version; do
        grep -q "\"$key\": \"" "$scratch/stdout" || fail "--gl $b --json: no \"$key\""
      done
      grep -q "\"backend\": \"$b\"" "$scratch/stdout" || fail "--gl $b --json: backend"
      # --gl over IBR_GL, a scene given or not
      ok "IBR_GL=bogus ibr-info --gl $b -s $scene" env IBR_GL=bogus "$ibr_info" --gl "$b" -s "$scene"
      cmp -s -- "$scratch/stdout" "$dir/$b.txt" || fail "--gl $b over IBR_GL=bogus differs"
    done
    ok "ibr-info --gl" env -u IBR_GL "$ibr_info" --gl
    grep -q '^backend: osmesa$' "$scratch/stdout" || fail "auto: $(head -1 "$scratch/stdout"), expected osmesa"
    ;;
  render)
    ibr_render=$1
    mode=$2
    ibr_info=$(dirname -- "$ibr_render")/ibr-info
    egl_is_llvmpipe "$ibr_info" || { echo "skip: EGL does not render with llvmpipe here"; exit 0; }
    for ext in png exr; do
      aov=()
      [[ $ext == exr ]] && aov=(--aov Z,component,source,layer)
      args=(-s "$scene" --camera "$cam" --mode "$mode" "${aov[@]}")
      ok "--gl osmesa" "$ibr_render" "${args[@]}" --gl osmesa -o "$dir/osmesa.$ext"
      ok "--gl egl" "$ibr_render" "${args[@]}" --gl egl -o "$dir/egl.$ext"
      ok "IBR_GL=egl" env IBR_GL=egl "$ibr_render" "${args[@]}" -o "$dir/env.$ext"
      ok "--gl egl over IBR_GL=bogus" env IBR_GL=bogus "$ibr_render" "${args[@]}" --gl egl \
        -o "$dir/over.$ext"
      ok "--gl auto over IBR_GL=egl" env IBR_GL=egl "$ibr_render" "${args[@]}" --gl auto \
        -o "$dir/auto.$ext"
      for f in egl env over auto; do same "$dir/osmesa.$ext" "$dir/$f.$ext"; done
    done
    ;;
  synth)
    ibr_synth=$1
    ibr_info=$2
    egl_is_llvmpipe "$ibr_info" || { echo "skip: EGL does not render with llvmpipe here"; exit 0; }
    for b in osmesa egl; do
      ok "ibr-synth --gl $b" "$ibr_synth" teapot -o "$dir/$b" --views 2 --size 96x64 -q --gl "$b"
    done
    n=0
    for f in "$dir"/osmesa/*; do
      same "$f" "$dir/egl/$(basename -- "$f")"
      n=$((n + 1))
    done
    [[ $n -ge 5 ]] || fail "ibr-synth wrote only $n files"
    ;;
  *)
    echo "check-gl.sh: unknown case $case" >&2
    exit 2
    ;;
esac
echo "ok: gl $case"
