#!/usr/bin/env python3
"""Every relative link and path in the repository's Markdown files resolves.

usage: scripts/check_links.py [FILE.md ...]   (default: every tracked *.md)

Checked, outside fenced code blocks:
  - Markdown links and images `[text](target)`: a target without a scheme
    (http:, mailto:, ...) must exist relative to the file's folder (the
    `#anchor` part is ignored);
  - inline code spans that look like a path: a span without spaces or
    wildcards whose first component is an entry of the repository root or
    of the file's folder (`scripts/test.sh`, `src/lib.rs`, `web/page.html`)
    must exist relative to the one or the other; files that the build
    makes (under `target/`, `out/`, `node_modules/`) are not checked;
  - spans and links into `../shared/` (the third-party data folder) must
    name a file of scripts/shared_manifest.tsv or a folder holding some.
Prints each broken one as FILE:LINE: TARGET and exits 1 when there is any.
"""

import os
import re
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
CODE = re.compile(r"(?<!`)`([^`\n]+)`(?!`)")
GENERATED = ("target", "out", "node_modules")
NOT_A_PATH = re.compile(r"[\s*?{}<>|$=,;:()\[\]'\"]")


def tracked_markdown():
    listed = subprocess.run(["git", "-C", REPO, "ls-files", "--cached", "--others",
                             "--exclude-standard", "*.md"],
                            capture_output=True, text=True, check=True).stdout
    return sorted(set(line for line in listed.splitlines() if line))


def manifest_paths():
    paths = []
    with open(os.path.join(REPO, "scripts", "shared_manifest.tsv"), encoding="utf-8") as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                paths.append(line.split("\t")[1])
    return paths


def shared_ok(rest, listed):
    """`../shared/<rest>`: a listed file or a folder (prefix) of some."""
    rest = rest.strip("/")
    return rest == "" or any(p == rest or p.startswith(rest + "/") for p in listed)


def broken_targets(md, listed):
    here = os.path.dirname(os.path.join(REPO, md))
    roots = {e for e in os.listdir(REPO)} | {e for e in os.listdir(here)}
    in_fence = False
    with open(os.path.join(REPO, md), encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if line.lstrip().startswith("```"):
                in_fence = not in_fence
                continue
            if in_fence:
                continue
            for target in LINK.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                    continue
                path = target.split("#", 1)[0]
                if not path:
                    continue
                if not resolves(path, [here], listed):
                    yield number, target
            for span in CODE.findall(line):
                span = span.strip()
                if NOT_A_PATH.search(span) or "/" not in span or span.startswith("/"):
                    continue
                parts = span.split("/")
                first = parts[0]
                if any(part in GENERATED for part in parts):
                    continue
                if first == ".." or first == "." or first in roots:
                    if not resolves(span, [REPO, here], listed):
                        yield number, span


def resolves(path, bases, listed):
    for base in bases:
        full = os.path.normpath(os.path.join(base, path))
        shared = os.path.join(os.path.dirname(REPO), "shared")
        if full == shared or full.startswith(shared + os.sep):
            if shared_ok(os.path.relpath(full, shared) if full != shared else "", listed):
                return True
            continue
        if not (full == REPO or full.startswith(REPO + os.sep)):
            continue
        if os.path.exists(full):
            return True
    return False


def main(argv):
    files = argv or tracked_markdown()
    listed = manifest_paths()
    bad = 0
    for md in files:
        for number, target in broken_targets(md, listed):
            print(f"{md}:{number}: {target}", flush=True)
            bad += 1
    if bad:
        print(f"check_links.py: {bad} links or paths do not resolve in {len(files)} Markdown files",
              file=sys.stderr)
        return 1
    print(f"check_links.py: every relative link and path of {len(files)} Markdown files resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main([os.path.relpath(os.path.abspath(a), REPO) for a in sys.argv[1:]]))
