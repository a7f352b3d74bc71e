#!/usr/bin/env bash
# run-fuzzer.sh BINARY TARGET SECONDS WORKDIR: runs one libFuzzer target for SECONDS, niced,
# from a copy of fuzz/corpus/TARGET in WORKDIR/TARGET/corpus (fuzz/corpus is never written),
# with fuzz/regressions/TARGET as a second, read-only corpus folder (so every known finding runs
# first). New inputs go to the copy; crash-, timeout-, oom- and leak- files to
# WORKDIR/TARGET/artifacts; the log to WORKDIR/TARGET/log. Prints one line:
#   TARGET  SECONDS s  EXECUTIONS executions  CRASHES crashes
# (executions: stat::number_of_executed_units of -print_final_stats=1) and exits 1 when the run
# found anything or libFuzzer failed. Used by scripts/fuzz and the ctest fuzz.TARGET.short.
# IBR_FUZZ_ARGS adds libFuzzer options (e.g. -jobs=2).
set -euo pipefail
[[ $# -eq 4 ]] || { echo "usage: run-fuzzer.sh BINARY TARGET SECONDS WORKDIR" >&2; exit 2; }
bin=$1 target=$2 seconds=$3 work=$4/$2
src=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
cp -R "$src/corpus/$target/." "$work/corpus/"
dirs=("$work/corpus")
[[ -d $src/regressions/$target ]] && dirs+=("$src/regressions/$target")
# Symbolized reports where an llvm-symbolizer is installed; UB reports with their stack.
if [[ -z ${ASAN_SYMBOLIZER_PATH-} ]]; then
  for s in llvm-symbolizer-19 llvm-symbolizer; do
    if command -v "$s" >/dev/null; then
      export ASAN_SYMBOLIZER_PATH=$(command -v "$s")
      break
    fi
  done
fi
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
start=$(date +%s)
status=0
# ${IBR_FUZZ_ARGS-} unquoted on purpose: several options.
# shellcheck disable=SC2086
nice -n 10 "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/" ${IBR_FUZZ_ARGS-} "${dirs[@]}" \
  >"$work/log" 2>&1 || status=$?
elapsed=$(($(date +%s) - start))
execs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$work/log" | tail -n 1)
crashes=$(find "$work/artifacts" -type f \( -name 'crash-*' -o -name 'timeout-*' -o \
  -name 'oom-*' -o -name 'leak-*' \) | wc -l)
printf '%-16s %6s s %12s executions %3s crashes\n' "$target" "$elapsed" "${execs:-?}" "$crashes"
if [[ $status -ne 0 || $crashes -ne 0 ]]; then
  echo "$target: libFuzzer exited $status; log: $work/log" >&2
  grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|.*fuzz property failed|artifact_prefix|Test unit written)' \
    "$work/log" | head -n 20 >&2 || true
  exit 1
fi
