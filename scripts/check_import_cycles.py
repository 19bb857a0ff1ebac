#!/usr/bin/env python3
"""Fails when two files of one crate import each other, directly or through
a circle of files (a file that imports a file that imports it: move the
shared type to its own module).

Each `.rs` file under CRATE/src is a module; its `use crate::…`,
`use super::…` and `use self::…` lines (at any indentation, brace groups
included) and the `crate::…` / `super::…` paths in its code (comments and
everything from the first `#[cfg(test)]` on left out: a unit-test module may
use a higher module) are edges to the deepest module file they name. Edges to a parent
module (a `mod.rs` or `lib.rs`, which re-export their children) are not
counted. A strongly connected set of two or more files is a circle.

Usage: scripts/check_import_cycles.py CRATE_DIR…
"""

import re
import sys
from pathlib import Path

USE = re.compile(r"^\s*(?:pub(?:\([a-z]+\))?\s+)?use\s+([^;]+);", re.M)
PATH = re.compile(r"\b(?:crate|super|self)(?:::\w+)+")
COMMENT = re.compile(r"//.*$", re.M)


def modules(src: Path) -> dict:
    """Module path (tuple of names) → file."""
    out = {}
    for path in src.rglob("*.rs"):
        parts = list(path.relative_to(src).with_suffix("").parts)
        if parts[-1] in ("mod", "lib", "main"):
            parts = parts[:-1]
        out[tuple(parts)] = path
    return out


def is_parent_file(path: Path) -> bool:
    return path.name in ("mod.rs", "lib.rs", "main.rs")


def targets(module: tuple, path: Path, text: str):
    """The module paths each `use` of the file names."""
    code = COMMENT.sub("", text).split("#[cfg(test)]")[0]
    for use in USE.findall(code) + PATH.findall(code):
        use = re.sub(r"\s+", "", use)
        head = [p for p in use.split("{")[0].split("::") if p]
        if not head:
            continue
        if head[0] == "crate":
            base = head[1:]
        elif head[0] == "super":
            supers = 0
            while supers < len(head) and head[supers] == "super":
                supers += 1
            # `super` of a file is its directory's module; of a mod.rs, the
            # module above it.
            parent = list(module[:-1])
            base = parent[: len(parent) - (supers - 1)] + head[supers:]
        elif head[0] == "self":
            base = list(module) + head[1:]
        else:
            continue
        yield base
        if "{" in use:
            inner = use[use.index("{") + 1 : use.rindex("}")]
            for item in re.split(r",(?![^{]*\})", inner):
                yield base + [p for p in item.split("{")[0].split("::") if p]


def deepest(mods: dict, names: list):
    for k in range(len(names), 0, -1):
        if tuple(names[:k]) in mods:
            return tuple(names[:k])
    return None


def circles(crate: Path) -> list:
    mods = modules(crate / "src")
    edges = {m: set() for m in mods}
    for module, path in mods.items():
        for names in targets(module, path, path.read_text()):
            target = deepest(mods, names)
            if target is None or target == module or is_parent_file(mods[target]):
                continue
            edges[module].add(target)
    # Tarjan's strongly connected components.
    index, low, stack, on, found = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted("/".join(m) + ".rs" for m in component))

    sys.setrecursionlimit(10_000)
    for v in edges:
        if v not in index:
            visit(v)
    return found


def main() -> int:
    failed = False
    for crate in sys.argv[1:]:
        for circle in circles(Path(crate)):
            failed = True
            print(f"{crate}: files that import each other: {' <-> '.join(circle)}")
    if not failed:
        print(f"check_import_cycles.py: no import circle between the files of {len(sys.argv) - 1} crates")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
