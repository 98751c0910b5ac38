#!/usr/bin/env python3
"""Lists the functions of C++ sources longer than a limit (default 60 lines), longest first:
the "no function over ~60 lines" rule of STYLE.md, measured. A function is a brace block opened
at namespace or class scope after a parameter list; its length counts the lines from its
signature's last line to its closing brace. Strings, characters and comments are skipped.
Usage: long_functions.py [--limit N] PATH..."""
import argparse
import pathlib
import re
import sys


def strip(text):
    """The text with comments and string/char literals blanked, line breaks kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" ")
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    text = strip(path.read_text())
    stack, head, line = [], [], 1
    for c in text:
        if c == "\n":
            line += 1
        if c == "{":
            before = "".join(head)
            if stack and stack[-1][0] in ("function", "block"):
                kind = "block"
            elif re.search(r"\bnamespace\b", before):
                kind = "namespace"
            elif re.search(r"\b(class|struct|union|enum)\b[^()]*$", before) or re.search(r"=\s*$", before):
                kind = "type"
            elif ")" in before:
                kind = "function"
            else:
                kind = "block"
            name = re.findall(r"([~\w:]+)\s*\(", before)
            stack.append((kind, line, name[0] if name else "?"))
            head = []
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "function":
                    yield name, start, line
            head = []
        elif c == ";":
            head = []
        else:
            head.append(c)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=60)
    ap.add_argument("paths", nargs="+")
    a = ap.parse_args()
    rows = []
    for p in a.paths:
        for f in sorted(pathlib.Path(p).rglob("*.[ch]pp")) if pathlib.Path(p).is_dir() else [pathlib.Path(p)]:
            for name, start, end in functions(f):
                if end - start + 1 > a.limit:
                    rows.append((end - start + 1, f"{f}:{start}", name))
    for n, where, name in sorted(rows, reverse=True):
        print(f"{n:4d}  {where}  {name}")
    print(f"long_functions: {len(rows)} function(s) over {a.limit} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
