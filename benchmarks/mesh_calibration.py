"""The corpus behind the mesh geometry rules: per-link statistics of example-robot-data.

For every link of at least 50 g with a valid inertia whose collision (else visual)
shapes include a mesh, compares the URDF's <inertial> with the body its meshes make
(`checks.mesh_body`) and prints the distributions the thresholds in docs/rules.md come
from, with the links each threshold would flag. Distinct links are counted once (the
corpus holds several variants of most robots).

    python benchmarks/mesh_calibration.py [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from _common import corpus_dir

CLEAN = ["panda.urdf", "solo12.urdf", "xarm7.urdf", "z1.urdf", "go2.urdf", "kinova.urdf",
         "so100.urdf", "ur3_robot.urdf", "ur10_robot.urdf", "talos_reduced.urdf",
         "g1_29dof_rev_1_0.urdf", "a1.urdf", "laikago.urdf", "solo.urdf"]


def link_records(path: Path) -> list[dict]:
    """The statistics of each judged link of one URDF."""
    from robodyn.checks.mesh_geometry import measure
    from robodyn.io.loading import load_description

    try:
        description = load_description(str(path), lenient=True)
    except Exception as exc:  # noqa: BLE001 - a survey records and goes on
        print(f"  {path.name}: {exc}")
        return []
    records = []
    for link, record in measure(description):
        record.update(urdf=path.name, link=link.name)
        records.append(record)
    return records


def percentiles(values: list[float]) -> str:
    return " / ".join(f"{v:.3g}" for v in np.percentile(values, [1, 5, 25, 50, 75, 95, 99]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write the per-link records to this file")
    args = parser.parse_args()
    start = time.perf_counter()
    records = [r for p in sorted(corpus_dir().rglob("*.urdf")) for r in link_records(p)]
    print(f"{len(records)} link records in {time.perf_counter() - start:.1f} s")
    seen, distinct = set(), []
    for r in records:
        key = (r["link"], round(r["mass"], 6), tuple(np.round(r["given"], 9)))
        if key not in seen:
            seen.add(key)
            distinct.append(r)
    print(f"{len(distinct)} distinct links; solid {sum(r['solid'] for r in distinct)}")
    for name in ("trace_ratio", "distance", "outside_rel", "density", "size_ratio",
                 "origin_fit", "axes_ratio"):
        values = [r[name] for r in distinct if r.get(name) is not None]
        print(f"{name:12s} percentiles 1/5/25/50/75/95/99: {percentiles(values)}")
    if args.json:
        Path(args.json).write_text(json.dumps(records, default=float, indent=0))


if __name__ == "__main__":
    main()
