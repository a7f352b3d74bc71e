#!/usr/bin/env bash
# check-help.sh TOOL_BINARY TOOL_NAME
# --help exits 0 and prints the usage on stdout; --version exits 0 and prints
# "TOOL_NAME X.Y.Z"; neither writes to stderr.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 2 ]] || { echo "usage: check-help.sh TOOL_BINARY TOOL_NAME" >&2; exit 2; }
bin=$1
name=$2
new_scratch
run_capture "$scratch" "$bin" --help
expect_rc 0 "$scratch" "$name --help"
grep -q "^Usage: $name \[OPTIONS\]" "$scratch/stdout" || { show "$scratch"; fail "--help: no usage line"; }
grep -q -- '--version' "$scratch/stdout" || { show "$scratch"; fail "--help: --version not listed"; }
[[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "--help printed on stderr"; }
run_capture "$scratch" "$bin" --version
expect_rc 0 "$scratch" "$name --version"
[[ $(<"$scratch/stdout") =~ ^$name\ [0-9]+\.[0-9]+\.[0-9]+$ ]] || { show "$scratch"; fail "--version: unexpected output"; }
[[ ! -s $scratch/stderr ]] || { show "$scratch"; fail "--version printed on stderr"; }
echo "ok: $name --help, --version"
