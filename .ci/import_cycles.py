#!/usr/bin/env python3
"""Import circles between the files of a module tree (default: src/app).

Each .rs file is a module; an edge A -> B means A names an item of B through a path
(`use super::x`, `crate::app::x::Y`, `x::Y` for a child module `x`), followed through `pub use` re-exports
to the file that defines the item (`--files`: counted as the re-exporting file's). `#[cfg(test)]` modules
are left out: tests may reach anywhere. Prints every strongly connected component with more than one file
and exits 1 when there is one. Usage: `python3 .ci/import_cycles.py [--files] [src/app]` from the root.
"""

import re
import sys
from pathlib import Path

ARGS = [a for a in sys.argv[1:] if not a.startswith("--")]
# `--files`: an item re-exported by a file counts as that file's (the stricter, file-level reading).
FOLLOW_REEXPORTS = "--files" not in sys.argv[1:]
ROOT = Path(ARGS[0] if ARGS else "src/app")
CRATE_PREFIX = ["crate"] + list(ROOT.relative_to("src").parts)


def module_path(file: Path) -> tuple:
    rel = file.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "mod":
        parts.pop()
    return tuple(parts)


def strip(source: str) -> str:
    # Comments, strings and char literals in one pass, so that each hides the others' markers.
    token = r"//[^\n]*|/\*.*?\*/|\"(?:\\.|[^\"\\])*\"|'(?:\\.|[^'\\])'"
    blank = {"/": "", '"': '""', "'": "' '"}
    source = re.sub(token, lambda m: blank[m.group(0)[0]], source, flags=re.S)
    # Drop `#[cfg(test)] mod name { ... }` blocks by brace matching.
    out, i = [], 0
    for m in re.finditer(r"#\[cfg\(test\)\]\s*(pub\s+)?mod\s+\w+\s*\{", source):
        if m.start() < i:
            continue
        out.append(source[i : m.start()])
        depth, j = 1, m.end()
        while depth and j < len(source):
            depth += {"{": 1, "}": -1}.get(source[j], 0)
            j += 1
        i = j
    out.append(source[i:])
    return "".join(out)


def expand_use(tree: str) -> list:
    """`a::{b, c::{d}}` -> ["a::b", "a::c::d"]."""
    tree = tree.strip()
    m = re.match(r"^(.*?)\{(.*)\}$", tree, flags=re.S)
    if not m:
        return [re.sub(r"\s+as\s+\w+$", "", tree)]
    prefix, inner = m.group(1), m.group(2)
    items, depth, cur = [], 0, ""
    for ch in inner:
        if ch == "," and depth == 0:
            items.append(cur)
            cur = ""
            continue
        depth += {"{": 1, "}": -1}.get(ch, 0)
        cur += ch
    items.append(cur)
    return [p for it in items if it.strip() for p in expand_use(prefix + it.strip())]


def main() -> int:
    files = {module_path(f): f for f in sorted(ROOT.rglob("*.rs"))}
    modules = set(files)
    sources = {m: strip(f.read_text()) for m, f in files.items()}

    def resolve(mod, path):
        """The module `path` (as written in `mod`) names, and the first segment after it."""
        parts = [s for s in re.split(r"\s*::\s*", path.strip()) if s]
        if not parts:
            return None, None
        children = {m[-1] for m in modules if len(m) == len(mod) + 1 and m[: len(mod)] == mod}
        if parts[0] == "crate":
            if parts[: len(CRATE_PREFIX)] != CRATE_PREFIX:
                return None, None
            base, rest = (), parts[len(CRATE_PREFIX) :]
        elif parts[0] in ("super", "self"):
            base = list(mod)
            while parts and parts[0] in ("super", "self"):
                if parts.pop(0) == "super":
                    if not base:
                        return None, None
                    base.pop()
            base, rest = tuple(base), parts
        elif parts[0] in children:
            base, rest = mod, parts
        else:
            return None, None
        target, k = base, 0
        while k < len(rest) and target + (rest[k],) in modules:
            target, k = target + (rest[k],), k + 1
        return target, (rest[k] if k < len(rest) else None)

    # Items a module re-exports: name -> (module of the `pub use` path, its item).
    reexports = {m: {} for m in modules}
    for mod, src in sources.items():
        for u in re.finditer(r"\bpub(?:\([^)]*\))?\s+use\s+([^;]+);", src):
            for p in expand_use(u.group(1)):
                target, item = resolve(mod, p)
                if target is not None and item:
                    reexports[mod][item] = target

    edges = {m: set() for m in modules}
    for mod, src in sources.items():
        paths = []
        for u in re.finditer(r"\buse\s+([^;]+);", src):
            paths += expand_use(u.group(1))
        paths += re.findall(r"\b(?:crate|super|self|[a-z_][a-z0-9_]*)(?:::[A-Za-z_][A-Za-z0-9_]*)+", src)
        for p in paths:
            target, item = resolve(mod, p)
            seen = set()
            while FOLLOW_REEXPORTS and target is not None and item in reexports.get(target, {}) and target not in seen:
                seen.add(target)
                target = reexports[target][item]
            if target is not None and target != mod:
                edges[mod].add(target)

    # Tarjan's strongly connected components.
    index, low, stack, on, sccs, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            sccs.append(comp)

    sys.setrecursionlimit(10000)
    for v in sorted(modules):
        if v not in index:
            visit(v)

    name = lambda m: str(files[m].relative_to(ROOT.parent))  # noqa: E731
    circles = [sorted(c) for c in sccs if len(c) > 1]
    for c in sorted(circles, key=len, reverse=True):
        members = set(c)
        print(f"circle of {len(c)} files:")
        for m in c:
            inner = sorted(name(t) for t in edges[m] if t in members)
            print(f"  {name(m)} -> {', '.join(inner)}")
    if not circles:
        print(f"no import circle in {ROOT}")
    return 1 if circles else 0


if __name__ == "__main__":
    sys.exit(main())
