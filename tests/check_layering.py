#!/usr/bin/python3
"""Every #include of Gyre's own headers follows the layer graph.

    tests/check_layering.py SOURCE_DIR LAYER:USED,USED ... main:USED

The graph is the one CMakeLists.txt links the libraries from (GYRE_USES_*),
passed as one argument per layer: `solver:base,fv,mesh,physics`. The layer
of a file is its folder, include/gyre/<layer>/ or source/<layer>/; the files
directly in source/ (main.cc) are the layer `main`. A file of layer L may
include <gyre/X/...> when X is L or is reached from L through the arrows.

Fails, naming the file, the line and the arrow, on
  - an include of a layer L may not reach (a back-arrow, or a side one),
  - a Gyre header included by a relative or quoted path,
  - a folder that is not a layer of the graph,
  - an arrow of the graph that no include uses (the libraries would link
    more than the code uses), or a cycle in the graph.
Tests and benchmarks sit above everything and are not checked.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def parse_graph(arguments):
    uses = {}
    for argument in arguments:
        layer, _, used = argument.partition(":")
        uses[layer] = [u for u in used.split(",") if u]
    for layer, used in uses.items():
        for u in used:
            if u not in uses:
                sys.exit(f"layering: the graph's arrow {layer} -> {u} names no layer")
    return uses


def reachable(uses, layer):
    seen, todo = set(), list(uses[layer])
    while todo:
        u = todo.pop()
        if u not in seen:
            seen.add(u)
            todo.extend(uses[u])
    return seen


def files_by_layer(root):
    """(layer, path relative to root) of every header and source file."""
    out = []
    for top in ("include/gyre", "source"):
        base = os.path.join(root, top)
        for folder, _, names in os.walk(base):
            for name in sorted(names):
                if not name.endswith((".h", ".cc")):
                    continue
                rel = os.path.relpath(os.path.join(folder, name), base)
                parts = rel.split(os.sep)
                layer = parts[0] if len(parts) > 1 else ("main" if top == "source" else "")
                out.append((layer, os.path.join(top, rel)))
    return sorted(out)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    root, uses = sys.argv[1], parse_graph(sys.argv[2:])
    errors = []
    for layer, used in uses.items():
        if layer in reachable(uses, layer):
            errors.append(f"the graph has a cycle through {layer}")
    if errors:
        sys.exit("\n".join("layering: " + e for e in errors))

    used_arrows = set()
    n_files = n_includes = 0
    for layer, path in files_by_layer(root):
        n_files += 1
        if layer not in uses:
            errors.append(f"{path}: folder '{layer}' is not a layer of the graph "
                          f"(CMakeLists.txt, GYRE_LAYERS)")
            continue
        allowed = reachable(uses, layer) | {layer}
        with open(os.path.join(root, path), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = m.group(2)
                if m.group(1) == '"' and ("gyre/" in target or target.startswith(".")):
                    errors.append(f"{path}:{number}: {line.strip()}: include Gyre's headers "
                                  f"as <gyre/<layer>/...>")
                    continue
                if not target.startswith("gyre/"):
                    continue
                n_includes += 1
                parts = target.split("/")
                to = parts[1] if len(parts) > 2 else ""
                if to not in uses or to == "main":
                    errors.append(f"{path}:{number}: {line.strip()}: '{to}' is not a layer")
                elif to not in allowed:
                    may = ", ".join(sorted(allowed - {layer})) or "no other layer"
                    errors.append(f"{path}:{number}: forbidden arrow {layer} -> {to} "
                                  f"({layer} may include {may})")
                elif to != layer:
                    used_arrows.add((layer, to))

    for layer, used in uses.items():
        for u in used:
            if (layer, u) not in used_arrows:
                errors.append(f"the arrow {layer} -> {u} of the graph is used by no include: "
                              f"remove it from GYRE_USES_{layer} in CMakeLists.txt")

    print("layers (each may include itself and what its arrows reach):")
    for layer, used in uses.items():
        print(f"  {layer:10s} -> {', '.join(used) if used else '-'}")
    if errors:
        print(f"\n{len(errors)} layering error(s):", file=sys.stderr)
        for e in errors:
            print("  " + e, file=sys.stderr)
        return 1
    print(f"\n{n_includes} includes of Gyre headers in {n_files} files follow the graph")
    return 0


if __name__ == "__main__":
    sys.exit(main())
