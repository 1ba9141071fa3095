#!/usr/bin/env python3
"""Checks that every reference in the docs resolves inside the repository.

For README.md and every docs/*.md:
* a relative Markdown link `[text](path#anchor)` names a file or folder that exists (relative to
  the page), and its `#anchor`, when the target is Markdown, is one of that page's headings (as
  GitHub spells heading anchors);
* a path in backticks that starts with one of the repository's top-level folders
  (`core/batch/fleet.cpp`, `tests/dds/e2e_kill.sh`, ...) exists, relative to the repository root;
* a source file named bare in backticks (`fleet_test.cpp`) exists somewhere in the repository;
* any `NAME.md` mentioned in the text exists (beside the page or at the root): a page that
  cites a document the repository does not hold sends its reader nowhere.
Paths with placeholders (DIR, N, <...>, *) and build outputs (build/, out/) are not files to
check. A name from another project is allowed only when listed in EXTERNAL with the reason.

Usage: doc_links.py REPO   (exit 0: every reference resolves; 1: each one that does not, printed)
"""
import os
import re
import subprocess
import sys

# Files of other projects that the docs cite by name, on purpose.
EXTERNAL = {
    "crazyflie_params.py": "RotorPy's Crazyflie parameters, the preset's source (docs/laws.md)",
}
SOURCE_EXT = (".cpp", ".hpp", ".h", ".c", ".py", ".sh", ".cmake", ".idl", ".supp", ".xml", ".glsl")
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
CODE = re.compile(r"`([^`\n]+)`")
MD_NAME = re.compile(r"(?<![\w/.-])([A-Za-z][\w.-]*\.md)\b")
PLACEHOLDER = re.compile(r"[<>*{}$]|(^|/)(DIR|NAME|PATH|FILE|ID|N|I|K)(/|$|[-.])|\.\.\.")


def tracked_files(repo):
    # Tracked files and the new ones git does not ignore: a page written but not yet committed (a
    # new docs/*.md) is checked, and the links to it resolve, before the commit that adds it.
    out = subprocess.run(["git", "-C", repo, "ls-files", "--cached", "--others", "--exclude-standard"],
                         capture_output=True, text=True, check=True).stdout
    return set(out.splitlines())


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`", "", heading.strip().lower())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # a link in a heading keeps its text
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors(path):
    seen, out, fence = {}, set(), False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                fence = not fence
            m = None if fence else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
            if m:
                s = slug(m.group(1))
                n = seen.get(s, 0)
                seen[s] = n + 1
                out.add(s if n == 0 else f"{s}-{n}")
    return out


def main():
    repo = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    files = tracked_files(repo)
    folders = {os.path.dirname(f) for f in files}
    folders |= {p for f in folders for p in [f[: i] for i in range(len(f)) if f[i] == "/"]}
    top = {f.split("/")[0] for f in files if "/" in f}
    basenames = {os.path.basename(f) for f in files}
    pages = ["README.md"] + sorted(f for f in files if re.fullmatch(r"docs/[^/]+\.md", f))
    anchor_cache = {}
    problems = []

    def exists(rel):
        rel = os.path.normpath(rel)
        return rel in files or rel in folders or rel == "."

    for page in pages:
        here = os.path.dirname(page)
        fence = False
        with open(os.path.join(repo, page), encoding="utf-8") as f:
            lines = f.read().splitlines()
        for n, line in enumerate(lines, 1):
            where = f"{page}:{n}"
            if line.startswith("```"):
                fence = not fence
            # Links (outside code blocks).
            for m in [] if fence else LINK.finditer(line):
                target = m.group(1) or m.group(2)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):
                    continue  # http:, https:, mailto:
                path, _, anchor = target.partition("#")
                rel = os.path.normpath(os.path.join(here, path)) if path else page
                if rel.startswith(".."):
                    problems.append(f"{where}: link '{target}' leaves the repository")
                    continue
                if not exists(rel):
                    problems.append(f"{where}: link '{target}': no file '{rel}' in the repository")
                    continue
                if anchor and rel.endswith(".md"):
                    if rel not in anchor_cache:
                        anchor_cache[rel] = anchors(os.path.join(repo, rel))
                    if anchor not in anchor_cache[rel]:
                        problems.append(f"{where}: link '{target}': '{rel}' has no heading with anchor '#{anchor}'")
            # Paths in backticks (also in code blocks: a command names files too).
            for m in CODE.finditer(line) if not fence else []:
                token = m.group(1).strip()
                for word in token.split():
                    word = word.strip("'\",;:()")
                    if not word or PLACEHOLDER.search(word) or word.startswith(("build/", "out/", "-")):
                        continue
                    head = word.split("/")[0]
                    if "/" in word and head in top:
                        if not exists(word.rstrip("/")):
                            problems.append(f"{where}: `{word}`: no such file or folder in the repository")
                    elif "/" not in word and word.endswith(SOURCE_EXT) and word not in EXTERNAL:
                        if word not in basenames:
                            problems.append(f"{where}: `{word}`: no file of that name in the repository")
            # Documents cited by name.
            for m in MD_NAME.finditer(line):
                name = m.group(1)
                if not (exists(os.path.join(here, name)) or exists(name) or name in basenames):
                    problems.append(f"{where}: '{name}': no such document in the repository")
    for p in problems:
        print(p)
    print(f"{len(pages)} pages; {len(problems)} references that do not resolve")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
