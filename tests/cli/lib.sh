# shellcheck shell=bash
# Shared helpers of the CLI test scripts (sourced; bash only).

# fail MESSAGE...: prints "TEST: FAILED: MESSAGE" on stderr and exits 1.
fail() {
  echo "$(basename -- "$0"): FAILED: $*" >&2
  exit 1
}

# run_capture DIR COMMAND...: runs COMMAND with stdout/stderr in DIR/stdout, DIR/stderr and
# its exit status in $rc.
run_capture() {
  local dir=$1
  shift
  "$@" >"$dir/stdout" 2>"$dir/stderr" </dev/null
  rc=$?
}

# show DIR: the captured output, for a failure message.
show() {
  echo "--- stdout:"; sed 's/^/| /' "$1/stdout"
  echo "--- stderr:"; sed 's/^/| /' "$1/stderr"
}

# expect_rc CODE DIR WHAT: fails unless the last run_capture exited with CODE.
expect_rc() {
  [[ $rc -eq $1 ]] || { show "$2" >&2; fail "$3: exit status $rc, expected $1"; }
}

# no_temp_files DIR: fails if DIR holds a temporary file of an atomic write (".*.tmp*").
no_temp_files() {
  local temps
  shopt -s nullglob
  temps=("$1"/.*.tmp*)
  shopt -u nullglob
  [[ ${#temps[@]} -eq 0 ]] || fail "temporary files left in $1: ${temps[*]}"
}

# new_scratch: a temporary folder removed on exit, in $scratch.
new_scratch() {
  scratch=$(mktemp -d "${TMPDIR:-/tmp}/ibr-cli.XXXXXX")
  trap 'rm -rf -- "$scratch"' EXIT
}
