#!/usr/bin/env python3
"""Writes scenes/meshes/bunny.obj, the Stanford bunny, from the npm package `bunny`.

The package (by Mikola Lysenko, public domain) holds the bunny of the Stanford 3D Scanning
Repository as two arrays in index.js: `positions` ([x, y, z] per vertex) and `cells`
([a, b, c] per triangle, 0-based). This script runs `npm pack bunny` in a temporary folder,
extracts the tarball, reads the two arrays and writes them as OBJ `v x y z` and `f a b c`
(1-based) lines, with a header that credits the data and names the package version.

    python3 scripts/make-bunny.py            # writes scenes/meshes/bunny.obj
    python3 scripts/make-bunny.py -o out.obj

Needs npm and access to the npm registry; nothing else is installed.
"""

import argparse
import json
import pathlib
import re
import subprocess
import tarfile
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent


def array(source: str, name: str) -> list:
    """The JSON array assigned to `exports.NAME` in the package's index.js."""
    match = re.search(r"exports\." + name + r"\s*=\s*(\[)", source)
    if not match:
        raise SystemExit(f"index.js has no exports.{name}")
    # The array runs to its matching bracket (it holds only numbers and brackets).
    depth = 0
    for i in range(match.start(1), len(source)):
        depth += {"[": 1, "]": -1}.get(source[i], 0)
        if depth == 0:
            return json.loads(source[match.start(1) : i + 1])
    raise SystemExit(f"exports.{name} in index.js is not closed")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-o", "--output", default=str(ROOT / "scenes" / "meshes" / "bunny.obj"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["npm", "pack", "bunny", "--silent"], cwd=tmp, check=True, stdout=subprocess.DEVNULL)
        (tarball,) = pathlib.Path(tmp).glob("bunny-*.tgz")
        with tarfile.open(tarball) as tar:
            tar.extractall(tmp, filter="data")
        package = pathlib.Path(tmp) / "package"
        meta = json.loads((package / "package.json").read_text())
        source = (package / meta.get("main", "index.js")).read_text()
    positions = array(source, "positions")
    cells = array(source, "cells")
    for p in positions:
        if len(p) != 3 or not all(isinstance(x, (int, float)) for x in p):
            raise SystemExit(f"a position is not three numbers: {p}")
    for c in cells:
        if len(c) != 3 or not all(isinstance(i, int) and 0 <= i < len(positions) for i in c):
            raise SystemExit(f"a cell is not three vertex indices: {c}")
    min_y = min(p[1] for p in positions)
    # The signed volume: positive when every face winds counter-clockwise seen from outside.
    volume = 0.0
    for a, b, c in cells:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = positions[a], positions[b], positions[c]
        volume += (ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx)) / 6
    winding = "counter-clockwise" if volume > 0 else "clockwise"
    lines = [
        "# The Stanford bunny.",
        "# Data: Stanford Computer Graphics Laboratory, the Stanford 3D Scanning Repository",
        "# (http://graphics.stanford.edu/data/3Dscanrep/).",
        f"# From the npm package {meta['name']} {meta['version']} by {meta.get('author', 'unknown')}"
        f" ({meta.get('license', 'no licence given')}), its `positions` and `cells`.",
        f"# Written by scripts/make-bunny.py. y is up; the lowest vertex is at y = {min_y};"
        f" the faces wind {winding} seen from outside (signed volume {volume:.6g}).",
        f"# {len(positions)} vertices, {len(cells)} triangles.",
    ]
    # repr() of a float is its shortest round-trip form, so the numbers are kept exactly.
    lines += [f"v {' '.join(repr(x) if isinstance(x, float) else str(x) for x in p)}" for p in positions]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in cells]
    pathlib.Path(args.output).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.output}: {len(positions)} vertices, {len(cells)} triangles")


if __name__ == "__main__":
    main()
