#!/usr/bin/env python3
"""Size of the code, for the restructuring's before/after (issue 13).

    scripts/code_metrics.py [--files 15] [--functions 15]

Prints the largest source files (lines) and the longest function bodies
(lines from the opening brace to the closing one). A function is a brace
block at namespace level (or a class member defined out of line) whose
header ends in ')' or ') const' and the like: a brace matcher that skips
strings, characters and comments, not a C++ parser; lambdas and nested blocks
count towards the function they sit in.
"""
import argparse
import pathlib
import re

FOLDERS = ["sph", "geometry", "studies", "optimize", "app", "tests"]


def strip_code(text):
    """The text with comments, strings and character literals blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = ")" + (m.group(1) if m else "") + '"'
            j = text.find(end, i)
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(n, j + 1)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


HEADER = re.compile(r"([A-Za-z_][\w:<>~,\s*&]*?)\s*\(([^;{}]*)\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>,\s*&]+)?\s*$", re.S)


def functions(path):
    code = strip_code(path.read_text(errors="replace"))
    result = []
    depth_kinds = []  # per open brace: 'ns', 'class', 'fn', 'other'
    fn_start = None
    last = 0
    for m in re.finditer(r"[{}]", code):
        pos = m.start()
        if code[pos] == "{":
            inside_fn = "fn" in depth_kinds
            head = code[last:pos]
            head_tail = head[-400:].strip()
            kind = "other"
            if not inside_fn:
                if re.search(r"\bnamespace\b[^;{}]*$", head_tail):
                    kind = "ns"
                elif re.search(r"\b(class|struct|union|enum)\b[^;{}()]*$", head_tail):
                    kind = "class"
                else:
                    stmt = re.split(r"[;{}]", head)[-1]
                    hm = HEADER.search(stmt.strip()) if stmt.strip() else None
                    if hm and not re.search(r"\b(if|for|while|switch|catch|return)\s*$", hm.group(1)):
                        kind = "fn"
                        name = re.sub(r"\s+", " ", hm.group(1).split()[-1]) if hm.group(1).split() else "?"
                        fn_start = (name, code.count("\n", 0, pos) + 1)
            depth_kinds.append(kind)
        else:
            kind = depth_kinds.pop() if depth_kinds else "other"
            if kind == "fn" and "fn" not in depth_kinds and fn_start:
                end_line = code.count("\n", 0, pos) + 1
                result.append((end_line - fn_start[1] + 1, fn_start[0], fn_start[1]))
                fn_start = None
        last = pos + 1
    return result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--files", type=int, default=15)
    ap.add_argument("--functions", type=int, default=15)
    ap.add_argument("--root", default=str(pathlib.Path(__file__).resolve().parent.parent))
    a = ap.parse_args()
    root = pathlib.Path(a.root)
    sources = [p for f in FOLDERS for p in (root / f).rglob("*") if p.suffix in (".cpp", ".hpp")]
    sizes = sorted(((len(p.read_text(errors="replace").splitlines()), p.relative_to(root)) for p in sources),
                   reverse=True)
    total = sum(s for s, _ in sizes)
    print(f"{len(sizes)} source files, {total} lines")
    print(f"largest {a.files}:")
    for s, p in sizes[: a.files]:
        print(f"  {s:5d}  {p}")
    fns = []
    for p in sources:
        if p.parts[len(root.parts)] == "tests":
            continue  # test cases are not procedures
        for length, name, line in functions(p):
            fns.append((length, name, f"{p.relative_to(root)}:{line}"))
    fns.sort(reverse=True)
    print(f"longest {a.functions} functions (tests excluded), lines:")
    for length, name, where in fns[: a.functions]:
        print(f"  {length:5d}  {name}  {where}")
    print(f"functions over 100 lines: {sum(1 for f in fns if f[0] > 100)}; over 60: {sum(1 for f in fns if f[0] > 60)}")


if __name__ == "__main__":
    main()
