#!/usr/bin/env python3
"""Checks that README.md's dependency table lists exactly the packages of scripts/packages.txt.
Usage: doc_packages.py README.md scripts/packages.txt   (exit 0: the same set; 1: the difference)
"""
import re
import sys

readme, packages = sys.argv[1], sys.argv[2]
text = open(readme, encoding="utf-8").read()
m = re.search(r"^## Dependencies.*?\n(.*?)(?=^## |\Z)", text, re.S | re.M)
if not m:
    sys.exit(f"{readme}: no '## Dependencies' section")
table = set()
for line in m.group(1).splitlines():
    if line.startswith("| `"):
        first_cell = line.split("|")[1]
        table |= set(re.findall(r"`([a-z0-9][a-z0-9.+-]*)`", first_cell))
listed = {l.strip() for l in open(packages) if l.strip() and not l.startswith("#")}
missing, extra = sorted(listed - table), sorted(table - listed)
if missing:
    print("in scripts/packages.txt but not in the README's table:", ", ".join(missing))
if extra:
    print("in the README's table but not in scripts/packages.txt:", ", ".join(extra))
print(f"{len(listed)} packages; table {'matches' if not (missing or extra) else 'differs'}")
sys.exit(1 if missing or extra else 0)
