"""Mesh reading: robodyn's STL, OBJ and COLLADA readers against trimesh's (pycollada for
COLLADA) on every such mesh file of example-robot-data, in this one process.

Both read the same bytes, already in memory, into triangles (trimesh with
`process=False`, the least it does); the import of trimesh is timed apart. The ratio is
why description/meshes/readers.py is kept.

    python benchmarks/meshes.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import io
import time

from _common import corpus_dir, median

KINDS = {".stl": "stl", ".obj": "obj", ".dae": "dae"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    files = [(p.read_bytes(), KINDS[p.suffix.lower()]) for p in sorted(corpus_dir().rglob("*"))
             if p.suffix.lower() in KINDS and p.is_file()]
    from robodyn.description.meshes.readers import read_triangles

    start = time.perf_counter()
    import trimesh

    imported = time.perf_counter() - start

    def ours() -> None:
        for data, kind in files:
            read_triangles(data, kind)

    def theirs() -> None:
        for data, kind in files:
            trimesh.load(io.BytesIO(data), file_type=kind, force="mesh", process=False)

    timings = {}
    for name, read in (("robodyn", ours), ("trimesh", theirs)):
        runs = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            read()
            runs.append(time.perf_counter() - start)
        timings[name] = median(runs)
    print(f"{len(files)} mesh files; trimesh's import {imported * 1e3:.0f} ms")
    for name, seconds in timings.items():
        print(f"{name:8s} median {seconds:7.2f} s")
    print(f"ratio {timings['trimesh'] / timings['robodyn']:.1f}x")


if __name__ == "__main__":
    main()
