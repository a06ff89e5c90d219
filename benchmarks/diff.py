"""`robodyn diff` of two git revisions of a 30-link robot: the whole process's time.

A chain of 30 links (29 revolute joints, effort limits, box visuals) is committed twice
in a throwaway repository (the second commit: one link heavier), and
`robodyn diff HEAD~1:arm.urdf HEAD:arm.urdf --format json` runs as a fresh process
(goal: ≤ 2 s, check on both sides included), interleaved with a hand-written baseline
(BASELINE: `git show` of both revisions, Pinocchio models, g at the same 2048 random
poses of each by one rneaInParallel call, the largest |Δg| per joint as JSON: the screen
alone, no search, no check). Printed: the whole-process seconds and the median of the
per-round ratios. No test times this.

    PYTHONPATH=src python benchmarks/diff.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

LINKS = 30
BASELINE = """
import json, subprocess, sys
import numpy as np, pinocchio as pin
texts = [subprocess.run(["git", "show", rev + ":arm.urdf"], capture_output=True, check=True,
                        text=True).stdout for rev in ("HEAD~1", "HEAD")]
models = [pin.buildModelFromXML(t) for t in texts]
q = np.random.default_rng(0).uniform(models[1].lowerPositionLimit, models[1].upperPositionLimit,
                                     (2048, models[1].nq)).T
g = [np.asarray(pin.rneaInParallel(1, pin.ModelPool(m, 1), np.asfortranarray(q),
                                   np.zeros((m.nv, 2048), order="F"),
                                   np.zeros((m.nv, 2048), order="F"))) for m in models]
json.dump({"worst": np.abs(g[1] - g[0]).max(axis=1).tolist()}, sys.stdout)
"""


def chain(heavy: int = -1) -> str:
    """A URDF of a LINKS-link serial arm; link `heavy` weighs twice as much."""
    parts = ['<?xml version="1.0"?>', '<robot name="chain30">', '<link name="base"/>']
    for i in range(1, LINKS):
        mass = 2.0 if i == heavy else 1.0
        parts.append(
            f'<link name="l{i}"><inertial><origin xyz="0 0 0.05"/><mass value="{mass}"/>'
            '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/>'
            '</inertial><visual><geometry><box size="0.04 0.04 0.1"/></geometry></visual>'
            '</link>')
        parent = "base" if i == 1 else f"l{i - 1}"
        axis = "0 1 0" if i % 2 else "1 0 0"
        parts.append(
            f'<joint name="j{i}" type="revolute"><parent link="{parent}"/>'
            f'<child link="l{i}"/><origin xyz="0 0 {0.0 if i == 1 else 0.1}"/>'
            f'<axis xyz="{axis}"/><limit lower="-2" upper="2" effort="500" velocity="2"/>'
            '</joint>')
    return "\n".join([*parts, "</robot>", ""])


def git(repo: Path, *arguments: str) -> None:
    subprocess.run(["git", "-C", str(repo), "-c", "user.name=b", "-c", "user.email=b@b",
                    *arguments], check=True, capture_output=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        repo = Path(folder)
        git(repo, "init", "-q")
        for heavy in (-1, 12):
            (repo / "arm.urdf").write_text(chain(heavy))
            git(repo, "add", "arm.urdf")
            git(repo, "commit", "-q", "-m", f"heavy {heavy}")
        env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
        command = [sys.executable, "-m", "robodyn", "diff", "HEAD~1:arm.urdf",
                   "HEAD:arm.urdf", "--format", "json"]
        times, ratios = [], []
        for _ in range(args.repeats):
            start = time.perf_counter()
            done = subprocess.run(command, cwd=repo, env=env, capture_output=True)
            times.append(time.perf_counter() - start)
            if done.returncode not in (0, 1):
                sys.exit(done.stderr.decode())
            start = time.perf_counter()
            subprocess.run([sys.executable, "-c", BASELINE], cwd=repo, env=env, check=True,
                           capture_output=True)
            ratios.append(times[-1] / (time.perf_counter() - start))
    load = os.getloadavg()[0]
    print(f"robodyn diff, two revisions of a {LINKS}-link robot: median "
          f"{statistics.median(times):.2f} s, best {min(times):.2f} s over {args.repeats} "
          f"runs (goal ≤ 2 s); {statistics.median(ratios):.2f}× the baseline script "
          f"(load {load:.1f})")


if __name__ == "__main__":
    main()
