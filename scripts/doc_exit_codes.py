#!/usr/bin/env python3
"""Checks that docs/cli.md's "Exit codes" tables say what each executable's --help says.

For every executable, the rows `| N | meaning |` under its bold name **`tool`** in the
"## Exit codes" section of docs/cli.md (the command-line reference, where the tables moved from
the README) must equal, in order, the "Exit status:" lines at the end of its --help output.
Usage: doc_exit_codes.py --bin BUILD/bin docs/cli.md    (exit 0: all agree; 1: the differences)
"""
import argparse
import os
import re
import subprocess
import sys

TOOLS = ["sightline-sim", "sightline-echo", "sightline-cmd", "sightline", "sightline-compare", "sightline-sweep"]


def doc_tables(path):
    text = open(path, encoding="utf-8").read()
    # The section runs to the next "## " heading or, as the last section of its page, to the end.
    m = re.search(r"^## Exit codes\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    if not m:
        raise SystemExit(f"{path}: no '## Exit codes' section")
    tables, current = {}, None
    for line in m.group(1).splitlines():
        head = re.match(r"^\*\*`([\w-]+)`\*\*", line)
        if head:
            current = head.group(1)
            tables[current] = []
        row = re.match(r"^\| (\d+) \| (.*) \|$", line)
        if row and current:
            tables[current].append((int(row.group(1)), row.group(2)))
    return tables


def help_table(binary):
    out = subprocess.run([binary, "--help"], capture_output=True, text=True, timeout=30).stdout
    tail = out.split("Exit status:", 1)
    if len(tail) < 2:
        return None
    return [(int(m.group(1)), m.group(2).strip()) for m in re.finditer(r"^  (\d+)  (.*)$", tail[1], re.M)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("page", help="the Markdown page with the '## Exit codes' section (docs/cli.md)")
    a = ap.parse_args()
    docs, bad = doc_tables(a.page), 0
    name = os.path.basename(a.page)
    for tool in TOOLS:
        got = help_table(f"{a.bin}/{tool}")
        want = docs.get(tool)
        if got is None:
            print(f"FAIL {tool} --help has no 'Exit status:' table")
            bad += 1
        elif want is None:
            print(f"FAIL {name} has no exit-code table for {tool}")
            bad += 1
        elif got != want:
            print(f"FAIL {tool}: --help says {got}\n     {name} says {want}")
            bad += 1
        else:
            print(f"ok   {tool}: exit codes {[c for c, _ in got]}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
