#!/usr/bin/env python3
"""check-function-length.py SOURCE_DIR: no top-level function definition in lib/**/*.{cpp,hpp}
and tools/**/*.{cpp,hpp} is over 120 lines, from its signature's first line (a template <...>
line included) to its closing brace. The code is clang-formatted: namespaces do not indent, so
a top-level function's body closes with "}" at column 0. Comments, string and character
literals (raw strings too) and preprocessor lines are blanked before braces are counted.
Functions defined inside a class body are not top-level, nor are lambdas and data tables
(a "{" after "=").

Prints "FILE:LINE: NAME is N lines (limit 120)" for each one over and exits 1; else prints
one line, how many functions it counted and the longest, and exits 0. Python 3 only."""
import pathlib
import re
import sys

LIMIT = 120


def blank(text):
    """`text` with comments, literals' contents and preprocessor lines as spaces (newlines
    kept, so offsets keep their line); a literal keeps its quotes."""
    out = list(text)
    n, i = len(text), 0

    def wipe(a, b):  # spaces over text[a:b], newlines kept
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    def line_start(k):  # only spaces before k on its line
        j = k - 1
        while j >= 0 and text[j] in " \t":
            j -= 1
        return j < 0 or text[j] == "\n"

    while i < n:
        c = text[i]
        if c == "#" and line_start(i):  # a directive, with its continuation lines
            j = i
            while j < n and (text[j] != "\n" or text[j - 1] == "\\"):
                j += 1
            wipe(i, j)
            i = j
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            wipe(i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            wipe(i, j)
            i = j
        elif c == '"':
            j = i
            while j > 0 and (text[j - 1].isalnum() or text[j - 1] == "_"):
                j -= 1
            if text[j:i] in ("R", "u8R", "uR", "UR", "LR"):  # R"delim(...)delim"
                delim = text[i + 1 : text.index("(", i)]
                end = text.index(")" + delim + '"', i) + len(delim) + 1
            else:
                end = i + 1
                while end < n and text[end] != '"':
                    end += 2 if text[end] == "\\" else 1
            wipe(i + 1, end)
            i = end + 1
        elif c == "'":
            j = i - 1
            while j >= 0 and (text[j].isalnum() or text[j] in "_'."):
                j -= 1
            if j + 1 < i and text[j + 1].isdigit():  # a digit separator: 1'000'000
                i += 1
                continue
            end = i + 1
            while end < n and text[end] != "'":
                end += 2 if text[end] == "\\" else 1
            wipe(i + 1, end)
            i = end + 1
        else:
            i += 1
    return "".join(out)


def matching(code, i):
    """The offset of the "}" that closes the "{" at offset i."""
    depth = 0
    for k in range(i, len(code)):
        if code[k] == "{":
            depth += 1
        elif code[k] == "}":
            depth -= 1
            if depth == 0:
                return k
    return len(code) - 1


def first_paren(head):
    """The offset of the parameter list's "(" in a declaration's head (not inside <...>), or -1."""
    angle = paren = 0
    for k, c in enumerate(head):
        if c == "<":
            angle += 1
        elif c == ">" and angle:
            angle -= 1
        elif c == "(" and angle == 0 and paren == 0:
            return k
        elif c in "([":
            paren += 1
        elif c in ")]":
            paren -= 1
    return -1


# An operator's name: its symbol becomes "@"s (the same length), so that "=" and "<" there are
# not an initializer or a template.
OPERATOR = re.compile(r"\boperator\b\s*(\(\)|\[\]|(?:new|delete)(?:\s*\[\])?|[^\w\s(]+)")


def classify(head):
    """What a "{" at namespace scope opens, from the text before it: ("namespace", ""),
    ("function", NAME), ("member", "") (a member's {} in a constructor's initializer list) or
    ("other", "") (a class, an enum, a data table, a lambda)."""
    h = " ".join(head.split())
    while True:  # template <...> and [[attributes]] before the declaration
        m = re.match(r"template\s*<", h)
        if m:
            depth, k = 1, m.end()
            while k < len(h) and depth:
                depth += {"<": 1, ">": -1}.get(h[k], 0)
                k += 1
            h = h[k:].lstrip()
            continue
        m = re.match(r"\[\[.*?\]\]\s*", h)
        if m:
            h = h[m.end() :]
            continue
        break
    h = re.sub(r"__attribute__\s*\(\((?:[^()]|\([^()]*\))*\)\)\s*", "", h)
    if re.match(r"(inline\s+)?namespace\b", h) or re.fullmatch(r'extern "\s*"', h):
        return "namespace", ""
    if re.match(r"(typedef\s+)?(class|struct|union|enum)\b", h):
        return "other", ""
    h2 = OPERATOR.sub(lambda m: "operator" + "@" * (len(m.group(0)) - len("operator")), h)
    p = first_paren(h2)
    if p < 0 or "=" in h2[:p]:  # no parameters, or auto f = [](...) {, or a table
        return "other", ""
    # A constructor's initializer list: a "{" right after a member's name is the member's.
    if re.search(r"\)\s*(noexcept\s*)?:(?!:)", h2[p:]) and re.search(r"[\w>]$", h2):
        return "member", ""
    m = re.search(r"[\w:~@]*$", h2[:p].rstrip())
    return "function", h[m.start() : m.end()].lstrip(":")


def functions(text):
    """(first line, last line, name) of every top-level function definition in `text`."""
    code = blank(text)
    line_of = [0] * (len(code) + 1)
    line = 1
    for k, c in enumerate(code):
        line_of[k] = line
        line += c == "\n"
    found, head, paren, i = [], None, 0, 0
    while i < len(code):
        c = code[i]
        if c.isspace():
            i += 1
            continue
        if head is None:
            head = i
        if c in "([":
            paren += 1
        elif c in ")]":
            paren -= 1
        elif c == ";" and paren == 0:
            head = None
        elif c == "}":  # a namespace's end
            head, paren = None, 0
        elif c == "{" and paren > 0:  # a lambda or braced value inside (...)
            i = matching(code, i) + 1
            continue
        elif c == "{":
            # Not the signature: lines of a macro's invocation before it, MACRO(...).
            while re.match(r"[ \t\n]*[A-Z][A-Z0-9_]*\((?:[^()\n]|\([^()\n]*\))*\)[ \t]*\n",
                           code[head:i]):
                head = code.index("\n", head) + 1
                head += len(code[head:i]) - len(code[head:i].lstrip())
            kind, name = classify(code[head:i])
            if kind == "namespace":
                head = None
            else:
                end = matching(code, i)
                if kind == "function":
                    found.append((line_of[head], line_of[end], name))
                    head = None
                i = end + 1
                continue
        i += 1
    return found


def main():
    if len(sys.argv) != 2:
        print("usage: check-function-length.py SOURCE_DIR", file=sys.stderr)
        return 2
    src = pathlib.Path(sys.argv[1])
    files = sorted(
        f for d in ("lib", "tools") for ext in ("cpp", "hpp") for f in (src / d).rglob("*." + ext)
    )
    if not files:
        print(f"check-function-length.py: FAILED: no sources under {src}/lib, {src}/tools",
              file=sys.stderr)
        return 1
    over, count, longest = [], 0, None
    for f in files:
        rel = f.relative_to(src).as_posix()
        for first, last, name in functions(f.read_text(encoding="utf-8")):
            n = last - first + 1
            count += 1
            if longest is None or n > longest[0]:
                longest = (n, rel, first, name)
            if n > LIMIT:
                over.append(f"{rel}:{first}: {name} is {n} lines (limit {LIMIT})")
    for o in over:
        print(o)
    if over:
        print(f"check-function-length.py: FAILED: {len(over)} functions over {LIMIT} lines "
              "(above)", file=sys.stderr)
        return 1
    n, rel, first, name = longest
    print(f"ok: {count} functions in {len(files)} files of lib/ and tools/, none over {LIMIT} "
          f"lines (the longest: {rel}:{first}: {name}, {n} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
