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
    from robodyn.description.load import load_description

    try:
        description = load_description(str(path), lenient=True)
    except Exception as exc:
        print(f"  {path.name}: {exc}")
        return []
    records = []
    for link, record in measure(description):
        record.update(urdf=path.name, link=link.name)
        records.append(record)
    return records


def percentiles(values: list[float]) -> str:
    return " / ".join(f"{v:.3g}" for v in np.percentile(values, [1, 5, 25, 50, 75, 95, 99]))


def criteria() -> dict[str, object]:
    """Each mesh rule's test at its threshold (as in checks/mesh_rules.py)."""
    from robodyn.checks import mesh_rules as m

    low, high = m.DENSITY_RANGE
    return {
        f"G001 CoM outside hull by > max({m.COM_MARGIN} m, {m.COM_FRACTION} diagonal)":
            lambda r: r["outside"] > max(m.COM_MARGIN, m.COM_FRACTION * r["diagonal"]),
        f"G002 trace ratio (solid and hull) outside 1/{m.TRACE_RATIO:g}..{m.TRACE_RATIO:g}":
            lambda r: all(not 1 / m.TRACE_RATIO <= r[k] <= m.TRACE_RATIO
                          for k in ("trace_ratio", "hull_trace_ratio")),
        f"G003 swap fit < {m.FIT} with distance > {m.MISFIT}, or anisotropy >= "
        f"{m.ANISOTROPY:g} and axes ratio > {m.AXES_RATIO:g}":
            lambda r: (r["swap_fit"] < m.FIT and r["distance"] > m.MISFIT)
            or (r["anisotropy"] >= m.ANISOTROPY and r["axes_ratio"] > m.AXES_RATIO),
        f"G004 size ratio > {m.SIZE_RATIO:g} or < 1/{m.SIZE_RATIO:g}":
            lambda r: not 1 / m.SIZE_RATIO <= r["size_ratio"] <= m.SIZE_RATIO,
        f"G005 density outside {low:g}..{high:g} kg/m³":
            lambda r: not low <= r["density"] <= high,
        f"G006 origin fit < {m.FIT}, distance and shift > {m.MISFIT}":
            lambda r: r["origin_fit"] < m.FIT and r["distance"] > m.MISFIT
            and r["origin_shift"] > m.MISFIT,
    }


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
                 "origin_fit", "swap_fit", "axes_ratio"):
        values = [r[name] for r in distinct if r.get(name) is not None]
        print(f"{name:12s} percentiles 1/5/25/50/75/95/99: {percentiles(values)}")
    for label, test in criteria().items():
        hits = [r for r in distinct if test(r)]  # type: ignore[operator]
        clean = [r for r in records if r["urdf"] in CLEAN and test(r)]  # type: ignore[operator]
        print(f"{label}: {len(hits)} of {len(distinct)} links, {len(clean)} on clean robots")
        for r in hits:
            print(f"    {r['urdf']} {r['link']}")
    if args.json:
        Path(args.json).write_text(json.dumps(records, default=float, indent=0))


if __name__ == "__main__":
    main()
