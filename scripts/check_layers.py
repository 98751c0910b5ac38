#!/usr/bin/env python3
"""The layering rule of docs/architecture.md, checked: a file in include/cgc/<layer>/ or
src/<layer>/ includes cgc headers of its own layer and of the layers below it only.
Prints each breach (file, line, included header) and exits non-zero if there is one.
Usage: check_layers.py [repository root]"""
import pathlib
import re
import sys

# Each layer and the layers it may use besides itself. io sits beside the stack: it serves the
# scenes and apps, and knows only the vocabulary and the mesh types it reads and writes.
BELOW = {
    "core": set(),
    "model": {"core"},
    "element": {"core", "model"},
    "mesh": {"core"},
    "io": {"core", "mesh"},
    "assembly": {"core", "model", "element", "mesh"},
    "path": {"core", "assembly"},
    "scene": {"core", "model", "element", "mesh", "assembly", "path", "io"},
}
INCLUDE = re.compile(r'#include\s+"cgc/(\w+)/[\w.]+"')


def layer_of(path, root):
    rel = path.relative_to(root).parts
    if rel[0] == "include" and len(rel) > 3:
        return rel[2]
    if rel[0] == "src" and len(rel) > 2:
        return rel[1]
    return None


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    breaches, files = [], 0
    for path in sorted(list((root / "include/cgc").rglob("*.hpp")) + list((root / "src").rglob("*.cpp"))):
        layer = layer_of(path, root)
        if layer is None:
            breaches.append(f"{path.relative_to(root)}: outside the layer folders")
            continue
        if layer not in BELOW:
            breaches.append(f"{path.relative_to(root)}: unknown layer '{layer}'")
            continue
        files += 1
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.search(line)
            if m and m.group(1) != layer and m.group(1) not in BELOW[layer]:
                breaches.append(f"{path.relative_to(root)}:{number}: {layer} includes {m.group(1)} ({line.strip()})")
    for b in breaches:
        print(b)
    print(f"check_layers: {files} files, {len(breaches)} breach(es)")
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())
