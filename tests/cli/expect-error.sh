#!/usr/bin/env bash
# expect-error.sh [--code N] [--fresh DIR] TOOL REGEX OUTPUT -- COMMAND [ARGS...]
#
# Runs COMMAND and checks the error contract of docs/design.md §9 / §5.3:
#   - the exit status is N (default 1; 2 for usage errors);
#   - stderr is exactly one line, starting with "TOOL: error: " and matching the extended
#     regular expression REGEX (POSIX ERE, bash =~);
#   - nothing is printed on stdout;
#   - OUTPUT (the path the command was asked to write; "-" for none) does not exist
#     afterwards, and its folder holds no temporary file ".*.tmp*".
# An argument "@EMPTY@" in COMMAND ARGS is passed as the empty string (CMake drops empty
# list elements, so a test cannot spell "" itself).
# --fresh DIR empties (or creates) DIR before running, so each test starts from a clean
# output folder. With IBR_ERRORS_LOG set, a passing case appends "NAME<TAB>CODE<TAB>LINE" to
# that file (NAME = DIR's last component; scripts/errors-doc).
set -uo pipefail

code=1
fresh=
while [[ $# -gt 0 ]]; do
  case $1 in
    --code) code=$2; shift 2 ;;
    --fresh) fresh=$2; shift 2 ;;
    *) break ;;
  esac
done
if [[ $# -lt 5 || $4 != "--" ]]; then
  echo "usage: expect-error.sh [--code N] [--fresh DIR] TOOL REGEX OUTPUT -- COMMAND [ARGS...]" >&2
  exit 2
fi
tool=$1
regex=$2
output=$3
shift 4

if [[ -n $fresh ]]; then
  rm -rf -- "$fresh"
  mkdir -p -- "$fresh"
fi
if [[ $output != "-" && ( -e $output || -L $output ) ]]; then
  echo "expect-error: precondition: $output exists before the command ran" >&2
  exit 1
fi

# (Few processes: every tool start already costs ~0.2 s.)
scratch=${TMPDIR:-/tmp}/ibr-cli-expect-error.$$
trap 'rm -f -- "$scratch.stdout" "$scratch.stderr"' EXIT
command=()
for a in "$@"; do
  [[ $a == @EMPTY@ ]] && a=
  command+=("$a")
done
"${command[@]}" >"$scratch.stdout" 2>"$scratch.stderr" </dev/null
rc=$?
IFS= read -r -d '' stderr_text <"$scratch.stderr"

problems=()
[[ $rc -eq $code ]] || problems+=("exit status $rc, expected $code")
mapfile -t lines <"$scratch.stderr"
if [[ ${#lines[@]} -ne 1 ]]; then
  problems+=("stderr has ${#lines[@]} lines, expected exactly 1")
else
  line=${lines[0]}
  [[ $line == "$tool: error: "* ]] || problems+=("stderr does not start with '$tool: error: '")
  [[ $line =~ $regex ]] || problems+=("stderr does not match /$regex/")
fi
[[ $stderr_text == *$'\n' ]] || problems+=("stderr does not end with a newline")
[[ ! -s $scratch.stdout ]] || problems+=("stdout is not empty")
if [[ $output != "-" ]]; then
  [[ ! -e $output && ! -L $output ]] || problems+=("output $output was created")
  dir=.
  [[ $output == */* ]] && dir=${output%/*}
  if [[ -d $dir ]]; then
    shopt -s nullglob
    temps=("$dir"/.*.tmp*)
    [[ ${#temps[@]} -eq 0 ]] || problems+=("temporary files left: ${temps[*]}")
  fi
fi

if [[ ${#problems[@]} -gt 0 ]]; then
  {
    echo "expect-error: FAILED: $*"
    for p in "${problems[@]}"; do echo "  - $p"; done
    echo "  --- stdout:"; sed 's/^/  | /' "$scratch.stdout"
    echo "  --- stderr:"; sed 's/^/  | /' "$scratch.stderr"
  } >&2
  exit 1
fi
echo "ok: ${lines[0]}"
# scripts/errors-doc collects every case for docs/errors.md: test name, exit status, message.
if [[ -n ${IBR_ERRORS_LOG:-} && -n $fresh ]]; then
  printf '%s\t%s\t%s\n' "${fresh##*/}" "$code" "${lines[0]}" >>"$IBR_ERRORS_LOG"
fi
