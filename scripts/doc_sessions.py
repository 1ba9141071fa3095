#!/usr/bin/env python3
"""Runs the shell sessions the docs show, as written, and checks what their comments claim.

A session is a fenced block whose info string is `sh session` (GitHub still highlights it as sh).
Each line is one command, run in order with bash from a scratch directory that has `build/bin`
(the binaries under test), `scenarios/` and `scripts/` (the repository's) in it. A comment at the end of a
line states what the command does:

    build/bin/sightline-cmd gains --k-z -1   # exit 4; prints 'must be >= 0'

* `exit N` at the start of the comment or after a `;`: the exit status (default 0; a pipeline's
  is its first failing command's, as with `set -o pipefail`). `prints 'TEXT'`: stdout or stderr
  contains TEXT (several may be given). Anything else in the comment is prose for the reader.
* A command ending in `&` runs in the background for the rest of the session (a sim in its own
  terminal); it is stopped with SIGTERM when the session ends. A line `wait` waits (60 s at
  most) until every background command has exited by itself.
* The DDS tools get a domain of this run's own: `--domain N` becomes `--domain D+N`, and a DDS
  tool without `--domain` gets `--domain D`, so sessions never meet other tests or users.

Usage: doc_sessions.py --bin BUILD/bin --repo REPO [--domain D] FILE.md...
Exit 0 when every session did what its text says; 1 otherwise (each mismatch is printed).
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

DDS_TOOLS = ("sightline-sim", "sightline-echo", "sightline-cmd", "sightline")
FENCE = re.compile(r"^```sh session\s*$")


def sessions(path):
    """(first line number, [(line number, text)]) for every `sh session` block of a Markdown file."""
    out, block, start = [], None, 0
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if block is None:
                if FENCE.match(line):
                    block, start = [], n
            elif line.startswith("```"):
                out.append((start, block))
                block = None
            elif line.strip():
                block.append((n, line))
    if block is not None:
        raise SystemExit(f"{path}:{start}: session block never closed")
    return out


def split_comment(line):
    """(command, comment): the comment is the text after the first ' #' outside quotes."""
    quote = None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i].rstrip(), line[i + 1:].strip()
    return line.rstrip(), ""


def expectations(comment):
    m = re.search(r"(?:^|;)\s*exit (\d+)\b", comment)
    return (int(m.group(1)) if m else 0), re.findall(r"prints '([^']*)'", comment)


TOOL = re.compile(r"(?<![\w/.-])(build/bin/)?(sightline-sim|sightline-echo|sightline-cmd|sightline)(?![\w.-])")


UNSEEN_TOOL = re.compile(r"[\w$./-]+/(sightline-sim|sightline-echo|sightline-cmd|sightline)(?![\w.-])")


def with_domain(command, domain):
    """Gives every DDS tool in `command` this run's domain (see the module doc)."""
    for m in UNSEEN_TOOL.finditer(command):
        if not m.group(0).startswith("build/bin/"):
            raise SystemExit(f"a session calls '{m.group(0)}': write build/bin/{m.group(1)} (the domain rewrite needs it)")
    out, pos = [], 0
    for m in TOOL.finditer(command):
        if m.start() < pos:
            continue
        # This tool's arguments end at the next pipe, list operator or background marker.
        end = re.search(r"\||&&|;|&\s*$", command[m.end():])
        stop = m.end() + (end.start() if end else len(command) - m.end())
        args = command[m.end():stop]
        if re.search(r"--domain[ =](\d+)", args):
            args = re.sub(r"--domain([ =])(\d+)", lambda d: f"--domain{d.group(1)}{domain + int(d.group(2))}", args)
        else:
            args = f" --domain {domain}" + args
        out.append(command[pos:m.end()] + args)
        pos = stop
    out.append(command[pos:])
    return "".join(out)


def run_session(path, start, lines, workdir, domain, env):
    failures, background = [], []
    print(f"--- {path}:{start}")
    try:
        for n, line in lines:
            command, comment = split_comment(line)
            if not command:
                continue
            if command == "wait":
                print(f"  [{n}] wait")
                for bn, bline, bp in background:
                    try:
                        bp.wait(timeout=60)
                    except subprocess.TimeoutExpired:
                        failures.append(f"{path}:{n}: wait\n    line {bn} ({bline}) still runs after 60 s")
                continue
            bg = command.endswith("&")
            command = with_domain(command.rstrip("&").rstrip(), domain)
            if bg:
                print(f"  [{n}] {command} &")
                background.append((n, line.strip(), subprocess.Popen(
                    ["bash", "-o", "pipefail", "-c", command], cwd=workdir, env=env, stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL, start_new_session=True)))
                time.sleep(0.3)
                continue
            code, texts = expectations(comment)
            t0 = time.time()
            # Its own process group, so a command that times out is stopped with all it started.
            p = subprocess.Popen(["bash", "-o", "pipefail", "-c", command], cwd=workdir, env=env,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                 start_new_session=True)
            try:
                output, _ = p.communicate(timeout=120)
                rc = p.returncode
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                output, _ = p.communicate()
                rc = None
            print(f"  [{n}] {command}  -> exit {rc} ({time.time() - t0:.1f} s)")
            problems = []
            if rc != code:
                problems.append(f"exit {rc}, the text says {code}")
            problems += [f"output lacks '{t}'" for t in texts if t not in output]
            if problems:
                tail = "\n".join("      " + l for l in output.strip().splitlines()[-8:])
                failures.append(f"{path}:{n}: {line.strip()}\n    " + "; ".join(problems) + "\n" + tail)
        # A background command may finish by itself (an echo with --count), but not fail: a sim
        # that left the regular set (exit 3) broke the session even if every line passed.
        for n, line, p in background:
            if p.poll() is not None and p.returncode != 0:
                failures.append(f"{path}:{n}: {line}\n    the background command exited {p.returncode}")
    finally:
        for _, _, p in background:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for _, _, p in background:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="directory of the binaries under test")
    ap.add_argument("--repo", required=True, help="repository root (for scenarios/ and scripts/)")
    ap.add_argument("--domain", type=int, default=10 + (os.getpid() * 7) % 200)
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "ROS_DISCOVERY_SERVER")}
    failures, count = [], 0
    with tempfile.TemporaryDirectory(prefix="doc-sessions-") as work:
        os.makedirs(os.path.join(work, "build"))
        os.symlink(os.path.abspath(a.bin), os.path.join(work, "build", "bin"))
        os.symlink(os.path.join(os.path.abspath(a.repo), "scenarios"), os.path.join(work, "scenarios"))
        os.symlink(os.path.join(os.path.abspath(a.repo), "scripts"), os.path.join(work, "scripts"))
        for path in a.files:
            for start, lines in sessions(path):
                count += 1
                failures += run_session(os.path.relpath(path, a.repo), start, lines, work, a.domain, env)
    for f in failures:
        print("FAIL " + f, file=sys.stderr)
    print(f"{count} sessions, {len(failures)} failed claims")
    if count == 0:
        print("no `sh session` blocks found", file=sys.stderr)
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
