#!/usr/bin/env bash
# check-man-options.sh TOOL_BINARY MAN_PAGE
# Every long option that `TOOL --help` prints appears in the man page's OPTIONS section, and
# every long option that section names is one that --help prints (roff's "\-" read as "-",
# font escapes dropped). Every short option of --help appears there too.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 2 ]] || { echo "usage: check-man-options.sh TOOL_BINARY MAN_PAGE" >&2; exit 2; }
bin=$1
page=$2
[[ -f $page ]] || fail "no man page $page"
help=$("$bin" --help) || fail "$bin --help failed"
# Plain text of the page: "\-" -> "-", "\(em" etc. and "\fB" "\fR" "\fI" "\fP" "\&" removed.
text=$(sed -E -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\f\[[A-Z]*\]//g' -e 's/\\&//g' "$page")
options() { grep -oE -- '(^|[^a-zA-Z0-9-])--[a-z][a-z-]*' | grep -oE -- '--[a-z][a-z-]*' | sed 's/-*$//' | sort -u; }
mapfile -t from_help < <(options <<<"$help")
# The OPTIONS section: from ".SH OPTIONS" to the next ".SH".
options_section=$(awk '/^\.SH/ { on = ($0 ~ /^\.SH +"?OPTIONS"?$/) } on' <<<"$text")
[[ -n $options_section ]] || fail "$page has no OPTIONS section"
mapfile -t from_man < <(options <<<"$options_section")
[[ ${#from_help[@]} -gt 0 ]] || fail "no long option found in --help"
# Membership by associative arrays, not `printf ... | grep -q`: under pipefail that pipeline
# fails at random when grep exits at its first match and printf gets SIGPIPE.
declare -A in_help=() in_man=()
for o in "${from_help[@]}"; do in_help[$o]=1; done
for o in "${from_man[@]}"; do in_man[$o]=1; done
missing=()
for o in "${from_help[@]}"; do
  [[ -n ${in_man[$o]:-} ]] || missing+=("$o")
done
[[ ${#missing[@]} -eq 0 ]] || fail "$page lacks ${missing[*]} (printed by --help)"
extra=()
for o in "${from_man[@]}"; do
  [[ -n ${in_help[$o]:-} ]] || extra+=("$o")
done
[[ ${#extra[@]} -eq 0 ]] || fail "$page names ${extra[*]}, which --help does not print"
# Short options: each "-x," of --help appears as "-x" in the page too.
mapfile -t shorts < <(grep -oE -- '^ +-[a-zA-Z],' <<<"$help" | grep -oE -- '-[a-zA-Z]')
for o in "${shorts[@]}"; do
  grep -qE -- "(^|[^a-zA-Z0-9-])$o([^a-zA-Z0-9-]|$)" <<<"$options_section" || fail "$page lacks short option $o"
done
echo "ok: $page documents ${#from_help[@]} long and ${#shorts[@]} short options of $(basename -- "$bin")"
