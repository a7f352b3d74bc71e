#!/usr/bin/env bash
# check-design-refs.sh SOURCE_DIR: every citation of the design document in the tracked files
# (git ls-files) names a section that docs/design.md has. Fails on
#   - any citation of the old contract in the form "DESIGN" + " §n" (cite docs/design.md), and
#   - "design.md §N" (also the end of a range "§N-M") where docs/design.md has no heading
#     numbered N ("## N." or "### N").
# Without git or outside a checkout it cannot list the files: exit 77 (skipped).
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
src=${1:?usage: check-design-refs.sh SOURCE_DIR}
design=$src/docs/design.md
[[ -f $design ]] || fail "$design: missing"
command -v git >/dev/null || { echo "skipped: git not found"; exit 77; }
git -C "$src" ls-files >/dev/null 2>&1 || { echo "skipped: $src is not a git checkout"; exit 77; }
export LC_ALL=C
# The section numbers docs/design.md defines: "## 6. Algorithms" -> 6, "### 6.3 Classify" -> 6.3.
sections=$(sed -nE 's/^##+ ([0-9]+(\.[0-9]+)*)\.? .*/\1/p' "$design" | sort -u)
[[ -n $sections ]] || fail "$design: no numbered headings"
bad=0
cd "$src" || fail "cannot enter $src"
# The old form; the pattern is written so that this script does not match itself.
old=$(git ls-files -z | xargs -0 grep -nH 'DESIGN[ ]§' -- 2>/dev/null)
if [[ -n $old ]]; then
  sed 's/^/old citation: /' <<<"$old" >&2
  bad=1
fi
while IFS= read -r hit; do
  [[ -n $hit ]] || continue
  loc=${hit%%:design.md*}
  refs=${hit#*§}
  for n in ${refs//-/ }; do
    if ! grep -qxF -- "$n" <<<"$sections"; then
      echo "$loc: design.md §$n: docs/design.md has no section $n" >&2
      bad=1
    fi
  done
done < <(git ls-files -z | xargs -0 grep -nHoE 'design\.md §[0-9]+(\.[0-9]+)*(-[0-9]+(\.[0-9]+)*)?' -- 2>/dev/null)
[[ $bad -eq 0 ]] || fail "citations of the design document that do not resolve (above)"
echo "ok: every design.md § citation names a section of docs/design.md ($(wc -l <<<"$sections") sections)"
