#!/usr/bin/env bash
# check-cli-doc.sh DOC TOOL_BINARY...   docs/cli.md matches each tool's --help: in the section
# "## TOOL", the table "| option | default | meaning |" names exactly the options that
# `TOOL --help` prints (but -h/--help), with the default "required" for a required option and,
# where --help states "(default X)" or "default: X", the default X; the table
# "| subcommand | option | default | meaning |" does the same for each subcommand's --help
# (every subcommand with an option of its own has a row). Needs python3.
set -uo pipefail
source "$(dirname -- "$0")/lib.sh"
[[ $# -ge 2 ]] || { echo "usage: check-cli-doc.sh DOC TOOL_BINARY..." >&2; exit 2; }
doc=$1
shift
[[ -f $doc ]] || fail "no $doc"
python3 - "$doc" "$@" <<'PY' || fail "$doc does not match --help (above)"
import os, re, subprocess, sys

def parse_help(text):  # [(option names, description, required)] of the Options: section
    rows, cur, on = [], None, False
    for line in text.splitlines():
        if line.startswith(("Options:", "Subcommands:")):
            on = line.startswith("Options:")
            continue
        if not on:
            continue
        m = re.match(r"^  (-\S.*?)(\s{2,}(.*))?$", line)
        if m:
            cur = [m.group(1).split()[0], m.group(3) or "", "REQUIRED" in m.group(1)]
            rows.append(cur)
        elif cur and line.startswith("   "):
            cur[1] += (" " if cur[1] else "") + line.strip()
    return [r for r in rows if not r[0].startswith("-h,")]

def default(desc, required):
    if required:
        return "required"
    m = re.search(r"\(default:? ([^;)]*)", desc) or re.search(r"default:? ([^;)]*?)(\)|;|$)", desc)
    return m.group(1).strip() if m else None

def subcommands(text):
    if "Subcommands:" not in text:
        return []
    return re.findall(r"^  ([a-z][a-z-]*)\s", text.split("Subcommands:")[1], re.M)

doc = open(sys.argv[1]).read()
problems = []
for binary in sys.argv[2:]:
    tool = os.path.basename(binary)
    m = re.search(r"^## " + re.escape(tool) + r"\n(.*?)(?=^## |\Z)", doc, re.M | re.S)
    if not m:
        problems.append(f"{tool}: no section")
        continue
    section = m.group(1)
    table, subtable = {}, {}
    for line in section.splitlines():
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        if len(cells) == 3 and cells[0].startswith("`"):
            table[cells[0].strip("`")] = cells[1]
        elif len(cells) == 4 and cells[1].startswith("`"):
            subtable[(cells[0], cells[1].strip("`"))] = cells[2]
    help_text = subprocess.run([binary, "--help"], capture_output=True, text=True).stdout
    want = {}
    for names, desc, req in parse_help(help_text):
        want[names.replace(",", ", ")] = default(desc, req)
    sub_want = {}
    for s in subcommands(help_text):
        h = subprocess.run([binary, s, "--help"], capture_output=True, text=True).stdout
        for names, desc, req in parse_help(h):
            sub_want[(s, names)] = default(desc, req)
    for got, exp, what in ((table, want, ""), (subtable, sub_want, "subcommand ")):
        for k in exp.keys() - got.keys():
            problems.append(f"{tool}: {what}option {k} of --help is not in the table")
        for k in got.keys() - exp.keys():
            problems.append(f"{tool}: {what}option {k} of the table is not in --help")
        for k in exp.keys() & got.keys():
            if exp[k] is not None and got[k] != exp[k]:
                problems.append(f"{tool}: {what}{k}: default {got[k]!r} in the table, {exp[k]!r} in --help")
for p in problems:
    print("check-cli-doc:", p, file=sys.stderr)
sys.exit(1 if problems else 0)
PY
