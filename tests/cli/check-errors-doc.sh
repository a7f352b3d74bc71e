#!/usr/bin/env bash
# check-errors-doc.sh CTEST BUILD_DIR DOC: every end-to-end error test (cli.*.error.*,
# cli.*.usage.*) has its row in docs/errors.md (scripts/errors-doc writes it), and the file
# lists no test that no longer exists.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 3 ]] || { echo "usage: check-errors-doc.sh CTEST BUILD_DIR DOC" >&2; exit 2; }
mapfile -t tests < <(cd -- "$2" && "$1" -N -R '^cli\.[a-z]+\.(error|usage)\.' |
                     sed -n 's/^ *Test *#[0-9]*: \(cli\.[^ ]*\)$/\1/p' |
                     grep -E '^cli\.[a-z]+\.(error|usage)\.' | sort)
[[ ${#tests[@]} -ge 40 ]] || fail "only ${#tests[@]} error tests found"
mapfile -t listed < <(sed -n 's/^| `\(cli\.[^`]*\)` .*/\1/p' "$3" | sort)
missing=$(comm -23 <(printf '%s\n' "${tests[@]}") <(printf '%s\n' "${listed[@]}"))
stale=$(comm -13 <(printf '%s\n' "${tests[@]}") <(printf '%s\n' "${listed[@]}"))
[[ -z $missing ]] || fail "not in $3 (run scripts/errors-doc): $(echo $missing)"
[[ -z $stale ]] || fail "in $3 but no longer tests: $(echo $stale)"
echo "ok: ${#tests[@]} error tests, all in $3"
