#!/usr/bin/env bash
# check-faults.sh IBR_SYNTH IBR_PAINT IBR_CUT IBR_LAYER IBR_IMPORT IBR_RENDER IBR_SCENE CASE
# (run in the fixture folder, after make-fixtures.sh)
#
# An interrupted or failing write never damages the previous output and never leaves a
# temporary file behind (lib/core/file_io.hpp). CASE is "fixture" (ctest cli.faults.fixture.data:
# writes faults/: a 512x512 dining room of 3 references, a state with every reference pixel
# painted, ~10 MB, and the previous outputs) or FAULT_WHAT, WHAT one of
#   cut layer import   an edit state of ~10 MB (ibr-cut, ibr-layer move, ibr-import)
#   render_png         a 1024x1024 PNG render (ibr-render)
#   render_exr         a 1024x1024 EXR render with the AOVs Z, component, source, layer
#   scene              a manifest (ibr-scene --from-transforms)
# and FAULT one of
#   kill        SIGKILL after increasing delays (steps of max(0.002 s, a tenth of a run), until
#               a run completes before the kill), and a few times right after the write's
#               temporary file appears: each time the previous output is byte-identical and
#               the folder holds nothing new but, at most, the killed process's temporary file
#               (".STEM.tmpPID.EXT": SIGKILL runs no cleanup); the next write of the target
#               removes those; SIGTERM and SIGHUP while the temporary file exists leave none;
#               a run to the end gives the bytes of an undisturbed run
#   fsize       the file-size limit (ulimit -f) below the output's size: exit 1, one line
#               "TOOL: error: OUT: cannot write: File too large", the previous output intact,
#               nothing new in the folder
#   unwritable  an output under /proc (no file can be created there, even by root) and under a
#               regular file: exit 1, one "cannot write" line, nothing created
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 8 ]] || {
  echo "usage: check-faults.sh IBR_SYNTH IBR_PAINT IBR_CUT IBR_LAYER IBR_IMPORT IBR_RENDER IBR_SCENE CASE" >&2
  exit 2
}
ibr_synth=$1 ibr_paint=$2 ibr_cut=$3 ibr_layer=$4 ibr_import=$5 ibr_render=$6 ibr_scene=$7
case=$8
f=faults
big=$f/big/scene.json

if [[ $case == fixture ]]; then
  rm -rf -- "$f"
  mkdir -p -- "$f"
  "$ibr_synth" dining -o "$f/big" --views 3 --size 512x512 -q || fail "ibr-synth dining"
  "$ibr_synth" teapot -o "$f/teapot" --views 2 --size 160x120 -q || fail "ibr-synth teapot"
  "$ibr_paint" -s "$big" --box 0,0,511,511 --color 0.5,0.2,0.1 -o "$f/painted.json" ||
    fail "ibr-paint"
  "$ibr_cut" -s "$big" --ellipse 250,250,120,90 -o "$f/cut.json" || fail "ibr-cut"
  cp -- "$f/cut.json" "$f/prev.json"
  "$ibr_render" -s "$big" --width 1024 --height 1024 -o "$f/prev.png" || fail "ibr-render png"
  "$ibr_render" -s "$big" --width 1024 --height 1024 --aov Z -o "$f/prev.exr" || fail "ibr-render exr"
  printf 'not a folder\n' >"$f/file"
  size=$(stat -c %s -- "$f/painted.json")
  ((size > 5000000)) || fail "the painted state is only $size bytes"
  echo "ok: fixture ($size-byte state)"
  exit 0
fi

fault=${case%%_*}
what=${case#*_}
dir=out/faults-$case
rm -rf -- "$dir"
mkdir -p -- "$dir"
new_scratch

# The command that writes $1, in ${cmd[@]}; its tool's name in $tool; the previous output in
# $prev; whether its write lasts long enough to be caught by polling in $slow_write (a 10 MB
# state and its fsync; images are encoded in memory first, then written in milliseconds).
ext=json prev=$f/prev.json slow_write=1
case $what in
  render_png) ext=png prev=$f/prev.png slow_write=0 ;;
  render_exr) ext=exr prev=$f/prev.exr slow_write=0 ;;
  scene) slow_write=0 ;;
  cut | layer | import) ;;
  *) fail "unknown case $case" ;;
esac
command_for() {
  case $what in
    cut) tool=ibr-cut cmd=("$ibr_cut" -s "$big" -i "$f/painted.json" --ellipse 300,200,90,60 -o "$1") ;;
    layer) tool=ibr-layer cmd=("$ibr_layer" -s "$big" -i "$f/painted.json" -o "$1" move --translate 0.1,0,0) ;;
    import)
      tool=ibr-import
      cmd=("$ibr_import" -s "$big" -i "$f/painted.json" --from "$f/teapot/scene.json" -o "$1")
      ;;
    render_png) tool=ibr-render cmd=("$ibr_render" -s "$big" -i "$f/cut.json" --width 1024 --height 1024 -o "$1") ;;
    render_exr)
      tool=ibr-render
      cmd=("$ibr_render" -s "$big" -i "$f/cut.json" --width 1024 --height 1024
           --aov Z,component,source,layer -o "$1")
      ;;
    scene) tool=ibr-scene cmd=("$ibr_scene" --from-transforms transforms/transforms.json -o "$1") ;;
  esac
}

# listing DIR: the names in DIR, one a line, sorted.
listing() { LC_ALL=C ls -A -- "$1"; }

# The output of an undisturbed run, for comparison (written as the target itself: states and
# manifests hold paths relative to their folder); then the target, with the previous output.
out=$dir/out.$ext
command_for "$out"
start=$EPOCHREALTIME
run_capture "$scratch" "${cmd[@]}"
expect_rc 0 "$scratch" "$tool (undisturbed)"
run_s=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.3f", b - a }')
mv -- "$out" "$scratch/expected.$ext"
cp -- "$prev" "$out"
cmp -s -- "$out" "$scratch/expected.$ext" && fail "the previous output equals the new one"
listing "$dir" >"$scratch/before"

# after_fault PID WHAT: the previous output is intact, or (a kill after the rename) it is the
# whole new output, then put back to the previous one (and $renamed counts it); the folder
# holds what it held before and, at most, temporary files of killed processes: PID's and the
# earlier ones' that no run removed yet (a run removes them when it starts writing).
renamed=0
killed=()
after_fault() {
  killed+=("$1")
  if ! cmp -s -- "$prev" "$out"; then
    cmp -s -- "$out" "$scratch/expected.$ext" ||
      fail "$2: the previous output $out was changed, and is not the new output either"
    cp -- "$prev" "$out"
    ((renamed++))
  fi
  local extra
  extra=$(listing "$dir" | LC_ALL=C comm -13 "$scratch/before" - |
          grep -vxF -f <(printf ".out.tmp%s.$ext\n" "${killed[@]}"))
  [[ -z $extra ]] || fail "$2: new files in $dir: $extra"
}
# settled WHAT: no temporary file, the output is the undisturbed run's.
settled() {
  no_temp_files "$dir"
  cmp -s -- "$out" "$scratch/expected.$ext" || fail "$1: $out differs from an undisturbed run's"
  [[ $(listing "$dir") == "$(<"$scratch/before")" ]] || fail "$1: new files in $dir"
}
# wait_for_temp PID: returns 0 once PID's temporary file exists, 1 if PID ends first. (Polls
# every 2 ms with read -t on a pipe that stays empty: no sleep process per poll.)
exec {idle_fd}<> <(:)
wait_for_temp() {
  while kill -0 "$1" 2>/dev/null; do
    [[ -e $dir/.out.tmp$1.$ext ]] && return 0
    read -rt 0.002 -u "$idle_fd"
  done
  return 1
}
# signal_in_write SIG EXTRA: runs the command and, once its temporary file exists and EXTRA
# more seconds passed, sends it SIG; sets pid, rc (its exit status) and caught (1 if the
# signal was sent, 0 if the run ended before its temporary file was seen).
signal_in_write() {
  "${cmd[@]}" >/dev/null 2>"$scratch/stderr" </dev/null &
  pid=$!
  caught=0
  if wait_for_temp "$pid"; then
    [[ $2 == 0 ]] || sleep "$2"
    kill -"$1" "$pid" 2>/dev/null
    caught=1
  fi
  wait "$pid"
  rc=$?
}
# ended_first WHAT: when the last run exited 0 (it finished before the signal landed), checks
# it as settled, puts the previous output back and returns 0; otherwise returns 1.
ended_first() {
  ((rc == 0)) || return 1
  settled "$1"
  cp -- "$prev" "$out"
}

case $fault in
  kill)
    step=$(awk -v t="$run_s" 'BEGIN { s = t / 10; printf "%.3f", s < 0.002 ? 0.002 : s }')
    kills=0 leftovers=0
    # Sweeps of kills at growing delays, each until a run completes. Under load a run can
    # take less time than the undisturbed run measured (or the sleeps more), so a sweep may
    # land fewer than three kills: then another sweep, with half the step (down to 1 ms).
    for sweep in 1 2 3 4; do
      cp -- "$prev" "$out"  # a sweep's kills must leave the previous output
      delay=0
      while :; do
        "${cmd[@]}" >/dev/null 2>"$scratch/stderr" </dev/null &
        pid=$!
        sleep "$delay"
        kill -KILL "$pid" 2>/dev/null
        wait "$pid"
        rc=$?
        if ((rc == 0)); then
          settled "run to the end after killed runs (delay $delay s)"
          break
        fi
        ((rc == 137)) || { cat "$scratch/stderr" >&2; fail "killed after $delay s: exit status $rc, expected 137"; }
        after_fault "$pid" "killed after $delay s"
        [[ -e $dir/.out.tmp$pid.$ext ]] && ((leftovers++))
        ((kills++))
        delay=$(awk -v d="$delay" -v s="$step" 'BEGIN { printf "%.3f", d + s }')
        awk -v d="$delay" -v t="$run_s" 'BEGIN { exit !(d > 20 * t + 5) }' &&
          fail "the command never completed within $delay s"
      done
      ((kills >= 3)) && break
      step=$(awk -v s="$step" 'BEGIN { s = s / 2; printf "%.3f", s < 0.001 ? 0.001 : s }')
    done
    ((kills >= 3)) || fail "only $kills runs were killed in four sweeps (a run takes $run_s s)"
    # Kills while the temporary file is being written: at least four tries (0, 10, 30, 60 ms
    # after it appears), and more, up to 24, until one lands in the write (under load the
    # poller can be descheduled for the whole write of a slow_write target).
    cp -- "$prev" "$out"
    mid=0 tries=0
    extras=(0 0.01 0.03 0.06)
    while ((tries < 4 || (slow_write && mid == 0 && tries < 24))); do
      extra=${extras[tries % 4]}
      ((tries++))
      signal_in_write KILL "$extra"
      ended_first "a run that finished before the kill" && continue
      ((rc == 137)) || { cat "$scratch/stderr" >&2; fail "killed in the write: exit status $rc"; }
      after_fault "$pid" "killed in the write (+$extra s)"
      [[ -e $dir/.out.tmp$pid.$ext ]] && ((mid++, leftovers++))
    done
    if ((slow_write)); then
      ((mid >= 1)) || fail "no kill of $tries landed while the temporary file was written"
    fi
    # SIGTERM and SIGHUP while the temporary file exists remove it (and the run removes the
    # leftovers of the killed runs before it starts writing).
    for sig in TERM HUP; do
      signal_in_write "$sig" 0
      ended_first "a run that finished before SIG$sig" && continue
      ((caught)) || { cat "$scratch/stderr" >&2; fail "exit status $rc without a signal"; }
      ((rc == 128 + $(kill -l "$sig"))) || fail "SIG$sig: exit status $rc"
      after_fault 0 "SIG$sig in the write"
      no_temp_files "$dir"
    done
    # Leftovers of killed runs (if the last step left none, make one) go with the next write.
    printf 'half' >"$dir/.out.tmp$pid.$ext"  # (PID of an ended run)
    run_capture "$scratch" "${cmd[@]}"
    expect_rc 0 "$scratch" "$tool after the faults"
    settled "the run after the faults"
    echo "ok: $case: $kills timed kills (step $step s; a run takes $run_s s), $mid of $tries in the write, $renamed after the rename; $leftovers temporary files left by SIGKILL, removed by the next run"
    ;;
  fsize)
    size=$(stat -c %s -- "$scratch/expected.$ext")
    limit=$((size / 2048))  # ulimit -f counts 1024-byte blocks: half the output's size
    ((limit >= 1)) || fail "the output is too small ($size bytes) for a file-size limit"
    (ulimit -f "$limit" && exec "${cmd[@]}") >"$scratch/stdout" 2>"$scratch/stderr" </dev/null
    rc=$?
    expect_rc 1 "$scratch" "$tool under ulimit -f $limit"
    mapfile -t lines <"$scratch/stderr"
    [[ ${#lines[@]} -eq 1 && ${lines[0]} == "$tool: error: $out: cannot write: File too large" ]] ||
      { show "$scratch" >&2; fail "expected one line '$tool: error: $out: cannot write: File too large'"; }
    after_fault 0 "ulimit -f $limit"
    no_temp_files "$dir"
    echo "ok: $case: ${lines[0]} (limit $limit KiB, output $size bytes)"
    ;;
  unwritable)
    for target in "/proc/ibr-faults-$$.$ext" "$f/file/out.$ext"; do
      command_for "$target"
      run_capture "$scratch" "${cmd[@]}"
      expect_rc 1 "$scratch" "$tool -o $target"
      mapfile -t lines <"$scratch/stderr"
      [[ ${#lines[@]} -eq 1 && ${lines[0]} == "$tool: error: $target: cannot write: "* ]] ||
        { show "$scratch" >&2; fail "$target: expected one line '$tool: error: $target: cannot write: ...'"; }
      [[ ! -s $scratch/stdout ]] || fail "$target: printed on stdout"
      [[ ! -e $target ]] || fail "$target was created"
      shopt -s nullglob
      temps=(/proc/.ibr-faults-* /proc/ibr-faults-*)
      shopt -u nullglob
      [[ ${#temps[@]} -eq 0 ]] || fail "created in /proc: ${temps[*]}"
      [[ $(<"$f/file") == "not a folder" ]] || fail "$f/file was changed"
      echo "ok: ${lines[0]}"
    done
    [[ $(listing "$dir") == "$(<"$scratch/before")" ]] || fail "new files in $dir"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: $case"
