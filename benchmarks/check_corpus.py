"""Checking URDFs: `robodyn check` on the whole example-robot-data corpus, and on the
largest robot (tiago_dual, 101 joints), against a hand-written script.

The script does the core diagnostics by hand, per robot: build the model, then at 16
random configurations CRBA + eigvalsh + the Coriolis matrix + RNEA, then a 1000-step RK4
simulation of ABA from rest. robodyn runs every rule (about 40) on top. Both are fresh
processes, interleaved, in this one invocation; goal: within 1.5x on the corpus, and
tiago_dual in under 0.5 s (16 samples) and 4 s (256 samples). A second baseline runs
the same rules over the same files in as many processes (robodyn's `check_file` mapped
by a multiprocessing pool, findings printed as JSON): goal within 1.2x.

    python benchmarks/check_corpus.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from _common import corpus_dir, interleaved, median, robodyn_executable

SCRIPT = """
import sys
from pathlib import Path
import numpy as np
import pinocchio as pin
paths = [Path(p) for p in sys.argv[1:]]
paths = [q for p in paths for q in (sorted(p.rglob("*.urdf")) if p.is_dir() else [p])]
for path in paths:
    try:
        model = pin.buildModelFromXML(path.read_text())
    except Exception:
        continue
    if model.nv == 0:
        continue
    data = model.createData()
    rng = np.random.default_rng(0)
    low = np.where(np.isfinite(model.lowerPositionLimit), model.lowerPositionLimit, -np.pi)
    high = np.where(np.isfinite(model.upperPositionLimit), model.upperPositionLimit, np.pi)
    for _ in range(16):
        q = pin.neutral(model)
        v, a = rng.uniform(-1, 1, (2, model.nv))
        M = pin.crba(model, data, q)
        np.linalg.eigvalsh(np.triu(M) + np.triu(M, 1).T)
        pin.computeCoriolisMatrix(model, data, q, v)
        pin.rnea(model, data, q, v, a)
    q, v, tau, dt = pin.neutral(model), np.zeros(model.nv), np.zeros(model.nv), 1e-3
    def f(q, v):
        return pin.aba(model, data, q, v, tau)
    for _ in range(1000):
        k1v, k1a = v, f(q, v)
        k2v = v + 0.5 * dt * k1a
        k2a = f(pin.integrate(model, q, 0.5 * dt * k1v), k2v)
        k3v = v + 0.5 * dt * k2a
        k3a = f(pin.integrate(model, q, 0.5 * dt * k2v), k3v)
        k4v = v + dt * k3a
        k4a = f(pin.integrate(model, q, dt * k3v), k4v)
        q = pin.integrate(model, q, dt * (k1v + 2 * k2v + 2 * k3v + k4v) / 6)
        v = v + dt * (k1a + 2 * k2a + 2 * k3a + k4a) / 6
        pin.computeKineticEnergy(model, data, q, v) + pin.computePotentialEnergy(model, data, q)
"""


#: The same rules over the same files, by hand: robodyn's rule functions (`check_file`)
#: mapped over the URDFs by a multiprocessing pool of as many processes as check's
#: --jobs, the findings printed as JSON (the CLI's runner, ordering, evidence, rendering
#: and progress are what this leaves out).
SAME_RULES = """
import json
import multiprocessing
import sys
from pathlib import Path
from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file
jobs, folder = int(sys.argv[1]), Path(sys.argv[2])
paths = sorted(str(p) for p in folder.rglob("*.urdf"))
def findings(path):
    return [(f.rule, f.severity.label, f.message) for f in check_file(path, CheckOptions())]
with multiprocessing.get_context("fork").Pool(jobs) as pool:
    print(json.dumps(dict(zip(paths, pool.map(findings, paths, chunksize=1)))))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    corpus = str(corpus_dir())
    tiago = str(corpus_dir() / "tiago_description" / "robots" / "tiago_dual.urdf")
    robodyn = robodyn_executable()
    check = [robodyn, "check", "--format", "json", "--fail-on", "never", "--jobs", "2"]
    runs = interleaved({
        "script": [sys.executable, "-c", SCRIPT, corpus],
        "same rules": [sys.executable, "-c", SAME_RULES, "2", corpus],
        "robodyn": [*check, corpus],
        "robodyn -j 1": [*check[:-2], "--jobs", "1", corpus],
        "tiago 16": [*check, tiago],
        "tiago 256": [*check, "--samples", "256", tiago],
    }, args.repeats)
    script = median([t for t, _ in runs["script"]])
    count = len(list(Path(corpus).rglob("*.urdf")))
    print(f"{count} URDFs of example-robot-data")
    print(f"hand-written core diagnostics    median {script:6.2f} s")
    for name in ("robodyn", "robodyn -j 1"):
        ours = median([t for t, _ in runs[name]])
        title = f"{name} check, every rule"
        print(f"{title:32s} median {ours:6.2f} s   ratio {ours / script:.2f}x")
    same = median([t for t, _ in runs["same rules"]])
    ours = median([t for t, _ in runs["robodyn"]])
    print(f"the same rules by hand, 2 procs  median {same:6.2f} s   robodyn --jobs 2 ratio "
          f"{ours / same:.2f}x (goal <= 1.2x)")
    for name, goal in (("tiago 16", 0.5), ("tiago 256", 4.0)):
        ours = median([t for t, _ in runs[name]])
        print(f"check tiago_dual, {name.split()[1]:>3} samples    median {ours:6.2f} s   "
              f"(goal {goal:g} s)")


if __name__ == "__main__":
    main()
