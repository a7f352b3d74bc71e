#!/usr/bin/env bash
# check-examples.sh MAKE BIN TESTBIN EXAMPLES NAME   (ctest cli.examples.NAME; run in the
# fixture folder)
#
# Determinism and parallel safety of a whole edit sequence: runs examples/NAME/Makefile as
# scripts/run-examples does (make -C EXAMPLES/NAME BIN=BIN TESTBIN=TESTBIN OUT=OUT) into one
# scratch OUT (always the same path: states record the base scene's -s path, which contains
# it), twice: once; then, after "make clean", with make -j4 and LP_NUM_THREADS=1 (llvmpipe on
# one thread) and IBR_EXR_THREADS=1 (OpenEXR on one thread) at once.
#   - every file under OUT is byte-identical across the two runs, and the folders the same;
#   - after the first run "make -q" says everything is up to date (every rule made its target);
#   - no file is written by two rules (-o, --save-*, --sheet or ">" in "make -n");
#   - no temporary file of an atomic write (".*.tmp*") is left under OUT;
#   - "make clean" removes OUT;
#   - the inputs (every file under EXAMPLES: the Makefiles and their data files) keep their
#     bytes, and no file appears or disappears there (the tools run in EXAMPLES/NAME);
#   - nothing is written in the working directory make runs from, nor in TMPDIR.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"

[[ $# -eq 5 ]] || { echo "usage: check-examples.sh MAKE BIN TESTBIN EXAMPLES NAME" >&2; exit 2; }
make=$1 bin=$2 testbin=$3 examples=$4 name=$5
src=$examples/$name
[[ -f $src/Makefile ]] || fail "no $src/Makefile"
dir=$PWD/out/examples-$name
rm -rf -- "$dir"
mkdir -p -- "$dir/cwd" "$dir/tmp"
out=$dir/out
new_scratch

# inputs: the bytes of every file under EXAMPLES, and the names there.
inputs() {
  (cd -- "$examples" && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum &&
    find . | LC_ALL=C sort)
}
# snapshot FILE: every folder and every file's hash under OUT.
snapshot() {
  (cd -- "$out" && find . -type d | LC_ALL=C sort &&
    find . ! -type d -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum) >"$1"
}
# run LABEL [VAR=VALUE...] [-- MAKE-OPTIONS...]: make all into OUT, from an empty working
# directory, with TMPDIR an empty folder; the log in $scratch/LABEL.log.
run() {
  local label=$1 vars=() opts=()
  shift
  while [[ $# -gt 0 && $1 != -- ]]; do vars+=("$1"); shift; done
  [[ $# -gt 0 ]] && { shift; opts=("$@"); }
  local start=$EPOCHREALTIME
  (cd -- "$dir/cwd" && env TMPDIR="$dir/tmp" "${vars[@]}" "$make" --no-print-directory "${opts[@]}" \
     -C "$src" BIN="$bin" TESTBIN="$testbin" OUT="$out") >"$scratch/$label.log" 2>&1 ||
    { tail -n 30 "$scratch/$label.log" >&2; fail "$label: make failed"; }
  times+=("$label $(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }') s")
  local temps
  temps=$(find "$out" -name '.*.tmp*')
  [[ -z $temps ]] || fail "$label: temporary files left: $temps"
}
# clean: make clean removes OUT.
clean() {
  (cd -- "$dir/cwd" && "$make" --no-print-directory -C "$src" OUT="$out" clean) >"$scratch/clean.log" 2>&1 ||
    { cat "$scratch/clean.log" >&2; fail "make clean failed"; }
  [[ ! -e $out ]] || fail "make clean left $out"
}
# same LABEL: the outputs are those of the first run.
same() {
  snapshot "$scratch/$1.snap"
  diff "$scratch/first.snap" "$scratch/$1.snap" >&2 || fail "$1: the outputs differ from the first run's"
}

# Every output is written by one command: the paths after -o, --save-*, --sheet and ">" in
# the commands "make -n" prints for a build from nothing ("-o -" is a pipe; ">>" appends to
# what the same rule wrote).
(cd -- "$dir/cwd" && "$make" --no-print-directory -n -C "$src" BIN="$bin" TESTBIN="$testbin" OUT="$out") \
  >"$scratch/dry.log" 2>&1 || { cat "$scratch/dry.log" >&2; fail "make -n failed"; }
dups=$(grep -oE -- '(-o|--save-[a-z]+|--sheet|[^>]>) +[^ ;|&]+' "$scratch/dry.log" | awk '{ print $2 }' |
       grep -vxE -- '-|/dev/null|&?[0-9]' | LC_ALL=C sort | uniq -d)
[[ -z $dups ]] || fail "written by more than one command (not make -j safe): $dups"

times=()
inputs >"$scratch/inputs.before"
run first
snapshot "$scratch/first.snap"
(cd -- "$dir/cwd" && "$make" --no-print-directory -q -C "$src" BIN="$bin" TESTBIN="$testbin" OUT="$out") ||
  fail "make -q: not up to date after make (a rule does not make its target?)"
clean
run j4_one_thread LP_NUM_THREADS=1 IBR_EXR_THREADS=1 -- -j4
same j4_one_thread
inputs >"$scratch/inputs.after"
diff "$scratch/inputs.before" "$scratch/inputs.after" >&2 ||
  fail "the example's inputs changed, or files appeared or disappeared under $examples"
[[ -z $(ls -A -- "$dir/cwd") ]] || fail "written in the working directory: $(ls -A -- "$dir/cwd")"
[[ -z $(ls -A -- "$dir/tmp") ]] || fail "written in TMPDIR: $(ls -A -- "$dir/tmp")"
files=$(grep -c '^[0-9a-f]\{64\} ' "$scratch/first.snap")
echo "ok: $name: $files files, identical in 2 runs (${times[*]})"
