#!/usr/bin/env bash
# check-man-subcommands.sh TOOL_BINARY MAN_PAGE
# For a tool with subcommands: every subcommand that `TOOL --help` lists has an entry in the
# man page's SUBCOMMANDS section (".TP" then ".B"/".BI"/".BR" NAME), and every entry there is a
# subcommand --help lists. For each entry that names long options, those are the long options
# of `TOOL SUBCOMMAND --help` (but --help), both ways. (A subcommand --help is run only for
# those entries: every tool start costs ~0.2 s.)
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -eq 2 ]] || { echo "usage: check-man-subcommands.sh TOOL_BINARY MAN_PAGE" >&2; exit 2; }
bin=$1
page=$2
[[ -f $page ]] || fail "no man page $page"
help=$("$bin" --help) || fail "$bin --help failed"
# Plain text of the page, as in check-man-options.sh.
text=$(sed -E -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\f\[[A-Z]*\]//g' -e 's/\\&//g' "$page")
section=$(sed -n '/^\.SH  *"\{0,1\}SUBCOMMANDS"\{0,1\}$/,/^\.SH/p' <<<"$text" | sed '1d;$d')
[[ -n $section ]] || fail "$page has no SUBCOMMANDS section"
# The subcommands of --help: the lines of its "Subcommands:" block.
mapfile -t from_help < <(sed -n '/^Subcommands:$/,/^$/p' <<<"$help" | sed -n -E 's/^  ([a-z][a-z-]*)( .*)?$/\1/p' | sort -u)
[[ ${#from_help[@]} -gt 0 ]] || fail "--help lists no subcommand"
# The entries of the man page: the first word of the line after each ".TP".
mapfile -t from_man < <(sed -n '/^\.TP$/{n;p}' <<<"$section" | sed -n -E 's/^\.B[IR]? +"?([a-z][a-z-]*).*/\1/p' | sort -u)
[[ ${from_help[*]} == "${from_man[*]}" ]] ||
  fail "subcommands: --help lists ${from_help[*]}; $page describes ${from_man[*]}"
options() { grep -oE -- '(^|[^a-zA-Z0-9-])--[a-z][a-z-]*' | grep -oE -- '--[a-z][a-z-]*' | sed 's/-*$//' | grep -vx -- --help | sort -u; }
checked=0
for sub in "${from_man[@]}"; do
  # The entry: from its ".TP" line to the next ".TP"; its synopsis: up to a ".br" (a
  # synopsis with options ends so), else the name line (the prose may name global options).
  entry=$(sed -n -E "/^\\.B[IR]? +\"?$sub([ \"].*)?\$/,/^\\.TP\$/p" <<<"$section")
  if grep -qx '.br' <<<"$entry"; then entry=$(sed '/^\.br$/q' <<<"$entry"); else entry=$(head -n 1 <<<"$entry"); fi
  man_opts=$(options <<<"$entry" | tr '\n' ' ')
  [[ -n $man_opts ]] || continue
  sub_help=$("$bin" "$sub" --help) || fail "$bin $sub --help failed"
  help_opts=$(sed -n '/^Options:$/,$p' <<<"$sub_help" | options | tr '\n' ' ')
  [[ $man_opts == "$help_opts" ]] ||
    fail "$sub: $page names ${man_opts:-no option}; $sub --help prints ${help_opts:-none}"
  checked=$((checked + 1))
done
echo "ok: $page describes the ${#from_help[@]} subcommands of $(basename -- "$bin"), the options of $checked"
