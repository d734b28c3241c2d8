#!/usr/bin/env python3
"""Lengths of the longest functions (lines from the signature to the closing brace at column 0).

    ci/function_sizes.py [--rev REV] [--top N] [--include-tests]

Reads the working tree, or the tree of git revision REV. A rough brace count, not a C++ parser: it sees
functions defined at column 0 (namespace-level functions and out-of-class member functions), which is how
this code base is laid out. Used for the "functions short enough to read at once" habit (DEVELOPERS.md).
"""
import argparse
import pathlib
import re
import subprocess

SKIP = ("namespace", "struct", "class", "using", "template", "#", "extern", "static_assert", "enum", "typedef")


def function_lengths(path, text):
    out, lines, i = [], text.split("\n"), 0
    while i < len(lines):
        line = lines[i]
        if re.match(r"^[A-Za-z].*\(", line) and not line.startswith(SKIP) and not line.rstrip().endswith(";"):
            j = i
            while j < len(lines) and "{" not in lines[j] and not lines[j].rstrip().endswith(";"):
                j += 1
            if j < len(lines) and "{" in lines[j]:
                k = j
                while k < len(lines) and not lines[k].startswith("}"):
                    k += 1
                name = re.search(r"([A-Za-z_:~]+)\s*\(", line)
                out.append((k - i + 1, name.group(1) if name else line[:40], path))
                i = k + 1
                continue
        i += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rev", help="git revision (default: the working tree)")
    ap.add_argument("--top", type=int, default=15)
    ap.add_argument("--include-tests", action="store_true")
    a = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    if a.rev:
        files = subprocess.check_output(["git", "-C", root, "ls-tree", "-r", "--name-only", a.rev], text=True).split()
        read = lambda f: subprocess.check_output(["git", "-C", root, "show", f"{a.rev}:{f}"], text=True)
    else:
        files = subprocess.check_output(["git", "-C", root, "ls-files"], text=True).split()
        read = lambda f: (root / f).read_text()
    results = []
    for f in files:
        if f.endswith(".cpp") and (a.include_tests or "/tests/" not in f):
            results += function_lengths(f, read(f))
    for n, name, path in sorted(results, reverse=True)[: a.top]:
        print(f"{n:5d}  {name}  ({path})")


if __name__ == "__main__":
    main()
