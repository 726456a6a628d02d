#!/usr/bin/python3
"""Lines per source file and per function in include/ and source/, against
the limits the code keeps (files 800 lines, functions 150 lines).

    scripts/code-size.py [--files 800] [--functions 150] [--top 15]

A function is counted from the line that opens its body at namespace or
class depth to the line that closes it (brace matching after stripping
comments, strings and character literals), so a lambda counts toward the
function around it. Exit status 1 when a limit is exceeded.
"""
import argparse
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def strip(text):
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
    return re.sub(r"'(\\.|[^'\\\n])*'", "''", text)


def functions(path):
    """(name, first line, lines) of every function body in the file."""
    text = strip(open(path, encoding="utf-8").read())
    out, stack = [], []  # stack: (kind, line, name)
    line, pos = 1, 0
    for m in re.finditer(r"[{}\n]", text):
        c = m.group(0)
        if c == "\n":
            line += 1
            continue
        if c == "{":
            head = text[pos:m.start()]
            outer = all(k in ("namespace", "class") for k, _, _ in stack)
            if re.search(r"\b(namespace)\b[^;{}]*$", head):
                kind = "namespace"
            elif re.search(r"\b(class|struct|union|enum)\b[^;{}()]*$", head):
                kind = "class"
            elif outer and re.search(r"\)\s*(const|override|noexcept|final|\s)*(->[^{;]*)?(:[^{;]*)?$", head, re.S):
                kind = "function"
            else:
                kind = "block"
            name = ""
            if kind == "function":
                n = re.findall(r"([~\w:<>]+)\s*\(", head)
                name = n[0] if n else "?"
            stack.append((kind, line, name))
        else:
            if stack:
                kind, first, name = stack.pop()
                if kind == "function":
                    out.append((name, first, line - first + 1))
        pos = m.end()
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--files", type=int, default=800)
    p.add_argument("--functions", type=int, default=150)
    p.add_argument("--top", type=int, default=15)
    a = p.parse_args()
    paths = []
    for d in ("include", "source"):
        for base, _, names in os.walk(os.path.join(ROOT, d)):
            paths += [os.path.join(base, n) for n in names if n.endswith((".h", ".cc"))]
    sizes = sorted(((sum(1 for _ in open(f, encoding="utf-8")), os.path.relpath(f, ROOT)) for f in paths), reverse=True)
    funcs = sorted(((n, os.path.relpath(f, ROOT), first, name) for f in paths for name, first, n in functions(f)), reverse=True)
    print("longest files (limit %d lines):" % a.files)
    for n, f in sizes[: a.top]:
        print("  %5d  %s%s" % (n, f, "   <-- over" if n > a.files else ""))
    print("longest functions (limit %d lines):" % a.functions)
    for n, f, first, name in funcs[: a.top]:
        print("  %5d  %s:%d  %s%s" % (n, f, first, name, "   <-- over" if n > a.functions else ""))
    over_files = sum(n > a.files for n, _ in sizes)
    over_funcs = sum(n > a.functions for n, *_ in funcs)
    print("%d files, %d functions; %d files and %d functions over the limits" % (len(sizes), len(funcs), over_files, over_funcs))
    return 1 if over_files or over_funcs else 0


if __name__ == "__main__":
    sys.exit(main())
