#!/usr/bin/env python3
"""Checks that eva's sources include across layers only downwards.

    scripts/check_layers.py [ROOT]     (ROOT: the source tree, default: this one)

The layers, lowest first, are the folders of lib/ (each with its own
CMakeLists.txt builds one library, linking only the layers below it):

    common < map < path < solve < plan < sim < eval < app,
    common < solve,   common < log < sim

A file of layer L is one under lib/L/ (its public headers under
lib/L/include/eva/L/, its sources and internal headers beside them). It may
include
  - the public headers of L and of the layers below it ("eva/M/x.h");
  - the internal headers of L only ("x.h", in lib/L/; "M/x.h" names one of
    layer M's).
The build enforces the same rule (a layer's include roots are its own and
those of the layers below); this script says it in words, with the file and
line. The CLI (cli/) and the Python module (python/) may include every
public header and no internal one.
Prints one line per violation, "file:line: ...", and exits 1 if there is
any, 0 if there is none, 2 on bad usage.
"""
import os
import re
import sys

# Each layer and the layers it may use (besides itself).
BELOW = {
    "common": set(),
    "map": {"common"},
    "path": {"common", "map"},
    "solve": {"common"},
    "plan": {"common", "map", "path", "solve"},
    "log": {"common"},
    "sim": {"common", "map", "path", "solve", "plan", "log"},
    "eval": {"common", "map", "path", "solve", "plan", "log", "sim"},
    "app": {"common", "map", "path", "solve", "plan", "log", "sim", "eval"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SOURCE_SUFFIXES = (".h", ".cc")


def layer_of(relative_path):
    """The layer of a file under lib/ ('' if none), None for the CLI and Python."""
    parts = relative_path.split("/")
    if parts[0] in ("cli", "python"):
        return None
    if parts[0] == "lib" and len(parts) > 2:
        return parts[1]
    return ""


def violations_in(root, relative_path):
    layer = layer_of(relative_path)
    if layer is not None and layer not in BELOW:
        yield f"{relative_path}:1: folder of no known layer '{layer}' (known: {', '.join(BELOW)})"
        return
    with open(os.path.join(root, relative_path), encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            header = match.group(1)
            parts = header.split("/")
            where = f"{relative_path}:{number}"
            if parts[0] == "eva" and len(parts) > 2 and parts[1] in BELOW:
                target = parts[1]
                if layer is not None and target != layer and target not in BELOW[layer]:
                    yield (f"{where}: layer '{layer}' includes \"{header}\" of layer "
                           f"'{target}', which is above it (it may use: "
                           f"{', '.join(sorted(BELOW[layer])) or 'no other layer'})")
            elif len(parts) > 1 and parts[0] in BELOW and parts[0] != layer:
                owner = ("the CLI" if relative_path.startswith("cli/") else "the Python module"
                         ) if layer is None else f"layer '{layer}'"
                yield (f"{where}: {owner} includes \"{header}\", an internal header of layer "
                       f"'{parts[0]}' (only that layer may; make it public under "
                       f"lib/{parts[0]}/include/eva/{parts[0]}/ if it is part of the layer's interface)")


def sources(root):
    for top in ("lib", "cli", "python"):
        for directory, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if name.endswith(SOURCE_SUFFIXES):
                    path = os.path.relpath(os.path.join(directory, name), root)
                    path = path.replace(os.sep, "/")
                    if path.count("/") >= 2 or path.startswith(("cli/", "python/")):
                        yield path


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1] in ("-h", "--help")):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = argv[1] if len(argv) == 2 else os.path.join(os.path.dirname(__file__), "..")
    if not any(os.path.isdir(os.path.join(root, top)) for top in ("lib", "cli", "python")):
        print(f"check_layers.py: {root} has no lib/, cli/ or python/ folder", file=sys.stderr)
        return 2
    found = [v for path in sorted(sources(root)) for v in violations_in(root, path)]
    for violation in found:
        print(violation)
    checked = sum(1 for _ in sources(root))
    print(f"check_layers.py: {checked} files, {len(found)} include(s) crossing a layer "
          f"upwards or into another layer's internals", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
