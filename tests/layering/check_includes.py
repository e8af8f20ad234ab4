#!/usr/bin/env python3
"""Enforce the layer table of docs/ARCHITECTURE.md on every #include.

The table sits between <!-- layers:begin --> and <!-- layers:end --> with the
header | layer | folders | may include | Qt |. Each tracked source file belongs
to the layer whose folder is the longest prefix of its path; its quoted
includes of project folders must start with one of the layer's "may include"
folders, and a layer whose Qt cell is "no" may not include Qt headers.

Exit status: 0 clean, 1 violations, 2 missing or malformed table.
Standard library only (runs on Debian's /usr/bin/python3, 3.11).
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".cc")
# Top-level project folders: an include under one of them is a project include
# even when the table lists none of its subfolders (e.g. "app/foo.hpp").
TOP_FOLDERS = ("core/", "drivers/", "widgets/", "app/", "tests/")
HEADER = ["layer", "folders", "may include", "Qt"]
BEGIN, END = "<!-- layers:begin -->", "<!-- layers:end -->"

# Comments and literals, scanned together so that "//" or "/*" inside a
# string is not taken for a comment. Raw strings come before plain strings.
# The char literal takes exactly one (escaped) char so that digit separators
# (1'000'000) are not mistaken for literals.
TOKENS = re.compile(
    r"//[^\n]*"
    r"|/\*.*?(?:\*/|\Z)"
    r'|(?<![A-Za-z0-9_])(?:u8|[uUL])?R"([^()\\\s]{0,16})\(.*?\)\1"'
    r'|"(?:\\.|[^"\\\n])*"'
    r"|'(?:\\.|[^'\\\n])'",
    re.S,
)
INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*(?:"([^"\n]*)"|<([^>\n]*)>)', re.M)
# QObject, QString, QtCore/qglobal.h, QtTest: Q or Qt followed by an uppercase letter.
QT_HEADER = re.compile(r"^Qt?[A-Z]")


class TableError(Exception):
    pass


class Layer:
    def __init__(self, name, folders, allowed, qt):
        self.name, self.folders, self.allowed, self.qt = name, folders, allowed, qt


def parse_folders(cell, what, row, allow_empty=False):
    """`a/`, `b/` -> ["a/", "b/"]; every item must be backticked."""
    if not cell:
        if allow_empty:
            return []
        raise TableError(f"row '{row}': empty {what} cell")
    folders = []
    for item in cell.split(","):
        m = re.fullmatch(r"`([^`\s]+)`", item.strip())
        if not m or m.group(1).startswith(("/", ".")):
            raise TableError(f"row '{row}': bad {what} entry {item.strip()!r} "
                             "(expected `folder/` items separated by commas)")
        folders.append(m.group(1).rstrip("/") + "/")  # trailing slash: core/ never matches corex/
    return folders


def parse_table(doc_path):
    """Return the list of Layers of the table in doc_path, or raise TableError."""
    try:
        with open(doc_path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise TableError(f"cannot read {doc_path}: {e.strerror}")
    starts = [i for i, l in enumerate(lines) if l.strip() == BEGIN]
    ends = [i for i, l in enumerate(lines) if l.strip() == END]
    if len(starts) != 1 or len(ends) != 1 or ends[0] < starts[0]:
        raise TableError(f"{doc_path}: expected one '{BEGIN}' line followed by one '{END}' line")
    rows = [l.strip() for l in lines[starts[0] + 1:ends[0]] if l.strip().startswith("|")]
    cells = [[c.strip() for c in r.strip("|").split("|")] for r in rows]
    if len(cells) < 3 or cells[0] != HEADER:
        raise TableError(f"{doc_path}: the layer table needs the header "
                         f"'| {' | '.join(HEADER)} |', a separator row and at least one layer")
    if not all(re.fullmatch(r":?-+:?", c) for c in cells[1]) or len(cells[1]) != 4:
        raise TableError(f"{doc_path}: the second table row must be the "
                         "|---|---|---|---| separator")
    layers, owner = [], {}
    for row, c in zip(rows[2:], cells[2:]):
        if len(c) != 4:
            raise TableError(f"{doc_path}: row '{row}': expected 4 cells, found {len(c)}")
        name, folders_cell, allowed_cell, qt = c
        if not name or any(l.name == name for l in layers):
            raise TableError(f"{doc_path}: row '{row}': empty or duplicate layer name")
        if qt not in ("yes", "no"):
            raise TableError(f"{doc_path}: row '{row}': Qt cell must be 'yes' or 'no', not {qt!r}")
        try:
            folders = parse_folders(folders_cell, "folders", row)
            allowed = parse_folders(allowed_cell, "may include", row, allow_empty=True)
        except TableError as e:
            raise TableError(f"{doc_path}: {e}")
        for folder in folders:
            if folder in owner:
                raise TableError(f"{doc_path}: folder {folder} is in layers "
                                 f"'{owner[folder]}' and '{name}'")
            owner[folder] = name
        layers.append(Layer(name, folders, allowed, qt == "yes"))
    return layers


def longest_prefix(path, prefixes):
    best = None
    for p in prefixes:
        if path.startswith(p) and (best is None or len(p) > len(best)):
            best = p
    return best


def strip_comments(text):
    """Blank out comments and raw strings, keeping newlines so line numbers stay right."""
    def blank(m):
        s = m.group(0)
        return re.sub(r"[^\n]", " ", s) if s[0] == "/" or m.group(1) is not None else s
    return TOKENS.sub(blank, text)


def check(root, files, layers):
    """Return (files checked, includes seen, violations as 'path:line: message')."""
    by_folder = {f: l for l in layers for f in l.folders}
    project = set(TOP_FOLDERS) | set(by_folder) | {a for l in layers for a in l.allowed}
    n_files = n_includes = 0
    violations = []
    for rel in files:
        rel = rel.replace(os.sep, "/")
        folder = longest_prefix(rel, by_folder)
        if not rel.endswith(SOURCE_SUFFIXES) or folder is None:
            continue  # bench/, tools/, scripts/ ... belong to no layer
        layer = by_folder[folder]
        try:
            with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
                text = strip_comments(f.read())
        except FileNotFoundError:
            continue  # tracked but deleted in the working tree
        n_files += 1
        for m in INCLUDE.finditer(text):
            n_includes += 1
            line = text.count("\n", 0, m.start()) + 1
            quoted, angle = m.group(1), m.group(2)
            if quoted is not None:
                # Any allowed folder that prefixes the path wins; a path under
                # no project folder is relative or generated (ui_x.h, moc) and fine.
                if longest_prefix(quoted, project) and not longest_prefix(quoted, layer.allowed):
                    violations.append(f'{rel}:{line}: layer \'{layer.name}\' may not include '
                                      f'"{quoted}" (allowed: {", ".join(layer.allowed)})')
            elif not layer.qt and QT_HEADER.match(angle.strip()):
                violations.append(f"{rel}:{line}: layer '{layer.name}' may not include "
                                  f"Qt header <{angle.strip()}>")
    return n_files, n_includes, violations


def git_files(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True,
                         capture_output=True).stdout
    return [p for p in out.decode("utf-8", "replace").split("\0") if p]


def run(root, files=None):
    try:
        layers = parse_table(os.path.join(root, "docs", "ARCHITECTURE.md"))
    except TableError as e:
        print(f"check_includes: {e}", file=sys.stderr)
        return 2
    if files is None:
        try:
            files = git_files(root)
        except (OSError, subprocess.CalledProcessError) as e:
            print(f"check_includes: git ls-files failed in {root}: {e}", file=sys.stderr)
            return 2
    n_files, n_includes, violations = check(root, files, layers)
    for v in violations:
        print(v)
    print(f"check_includes: {n_files} files, {n_includes} includes, {len(violations)} violations")
    return 1 if violations else 0


SELF_TEST_TABLE = f"""# Architecture
{BEGIN}
| layer | folders | may include | Qt |
|---|---|---|---|
| core | `core/` | `core/` | no |
| drivers | `drivers/` | `core/`, `drivers/` | yes |
| widgets | `widgets/` | `core/`, `widgets/` | yes |
{END}
"""

# file -> content; lines marked "// BAD" must be reported, nothing else.
SELF_TEST_FILES = {
    "core/a.hpp": '#pragma once\n#include <vector>\n#include "core/b.hpp"\n'
                  "#  include <QString>  // BAD\n",
    "core/b.hpp": '#pragma once\n/* #include "drivers/x.hpp"\n   #include <QObject> */\n'
                  '// #include "app/studio/main.hpp"\n'
                  'const char* s = "/* not a comment";\n'
                  '# include "app/studio/main.hpp" // BAD\n'
                  'auto q = R"(\n#include <QtCore/qglobal.h>\n)"; int n = 1\'000;\n'
                  '#include "b_detail.hpp"\n',
    "drivers/x.hpp": '#include <QObject>\n#include "core/a.hpp"\n',
    "widgets/w.cpp": '#include <QWidget>\n#include "ui_w.h"\n#include "widgets/v.hpp"\n'
                     '#include "drivers/x.hpp" // BAD\n',
    "bench/b.cpp": '#include "drivers/x.hpp"\n#include <QString>\n',  # in no layer
}


def self_test():
    """Plant known violations in a temporary tree and check exactly those are reported."""
    expected = {f"{path}:{n}" for path, text in SELF_TEST_FILES.items()
                for n, line in enumerate(text.splitlines(), 1) if line.endswith("// BAD")}
    script = os.path.abspath(__file__)
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        for path, text in SELF_TEST_FILES.items():
            os.makedirs(os.path.join(tmp, os.path.dirname(path)), exist_ok=True)
            with open(os.path.join(tmp, path), "w") as f:
                f.write(text)
        os.makedirs(os.path.join(tmp, "docs"))
        doc = os.path.join(tmp, "docs", "ARCHITECTURE.md")

        def invoke(files):
            p = subprocess.run([sys.executable, script, "--root", tmp, "--files", *files],
                               capture_output=True, text=True)
            return p.returncode, p.stdout.splitlines(), p.stderr

        with open(doc, "w") as f:
            f.write(SELF_TEST_TABLE)
        rc, out, err = invoke(list(SELF_TEST_FILES))
        found = {":".join(l.split(":")[:2]) for l in out[:-1]}
        if rc != 1 or found != expected or len(out) != len(expected) + 1:
            failures.append(f"planted tree: rc={rc}, expected {sorted(expected)}, got:\n  "
                            + "\n  ".join(out + err.splitlines()))
        wanted = ["layer 'widgets' may not include \"drivers/x.hpp\" (allowed: core/, widgets/)",
                  "layer 'core' may not include Qt header <QString>"]
        for w in wanted:
            if not any(l.endswith(w) for l in out):
                failures.append(f"message missing: {w}")

        rc, out, _ = invoke(["core/a.hpp", "drivers/x.hpp"])
        if rc != 1 or len(out) != 2:
            failures.append(f"subset: rc={rc}, output {out}")
        rc, out, _ = invoke(["drivers/x.hpp", "bench/b.cpp"])
        if rc != 0 or out != ["check_includes: 1 files, 2 includes, 0 violations"]:
            failures.append(f"clean tree: rc={rc}, output {out}")

        for bad in (SELF_TEST_TABLE.replace("| no |", "| maybe |", 1),
                    SELF_TEST_TABLE.replace("| Qt |", "| qt |"),
                    SELF_TEST_TABLE.replace("`core/`, `drivers/`", "core/, drivers/"),
                    SELF_TEST_TABLE.replace(END, "")):
            with open(doc, "w") as f:
                f.write(bad)
            if invoke(["core/a.hpp"])[0] != 2:
                failures.append("a malformed table did not exit 2:\n" + bad)
        os.remove(doc)
        if invoke(["core/a.hpp"])[0] != 2:
            failures.append("a missing ARCHITECTURE.md did not exit 2")
    for f in failures:
        print(f"self-test FAILED: {f}")
    print(f"check_includes self-test: {'FAILED' if failures else 'ok'}")
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                   "..", ".."),
                    help="repository root (default: two levels above this script)")
    ap.add_argument("--files", nargs="+", metavar="PATH",
                    help="check these root-relative paths instead of `git ls-files`")
    ap.add_argument("--self-test", action="store_true", help="check the checker and exit")
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    return run(os.path.abspath(args.root), args.files)


if __name__ == "__main__":
    sys.exit(main())
