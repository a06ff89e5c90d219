"""Checking a folder of URDFs: `robodyn check` on the example-robot-data corpus.

Times one `robodyn check <corpus> --format json` invocation (goal: under a minute on
this machine) against a bare Pinocchio script that builds every model and factors its
mass matrix at the same number of sampled configurations, both as fresh processes in
this one run, and prints the ratio. robodyn does far more (36 rules, an RK4
simulation per robot); the ratio says what that costs.

    python benchmarks/check_corpus.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from pathlib import Path

from _common import corpus_dir, median, robodyn_executable, time_process

BARE = """
import sys
from pathlib import Path
import numpy as np
import pinocchio as pin
failed = 0
for path in sorted(Path(sys.argv[1]).rglob("*.urdf")):
    try:
        model = pin.buildModelFromXML(path.read_text(), True)
    except Exception:
        failed += 1
        continue
    data = model.createData()
    rng = np.random.default_rng(0)
    for _ in range(16):
        q = pin.randomConfiguration(model) if np.isfinite(
            model.upperPositionLimit).all() else pin.neutral(model)
        M = pin.crba(model, data, q)
        try:
            np.linalg.cholesky(np.triu(M) + np.triu(M, 1).T)
        except np.linalg.LinAlgError:
            pass
print(failed)
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    corpus = str(corpus_dir())
    robodyn = robodyn_executable()
    cache = tempfile.mkdtemp(prefix="robodyn-bench-")
    env = {**os.environ, "ROBODYN_CACHE_DIR": cache}
    command = [robodyn, "check", corpus, "--format", "json", "--fail-on", "never"]
    cold = time_process(command, 1, env)[0]
    ours, bare = [], []
    for _ in range(args.repeats):
        ours += time_process(command, 1, env)
        bare += time_process([sys.executable, "-c", BARE, corpus], 1)
    shutil.rmtree(cache, ignore_errors=True)
    count = len(list(Path(corpus).rglob("*.urdf")))
    print(f"{count} URDFs of example-robot-data")
    print(f"bare Pinocchio build + 16 x crba/Cholesky  median {median(bare):6.2f} s")
    print(f"robodyn check, every rule (cached parse)   median {median(ours):6.2f} s   "
          f"ratio {median(ours) / median(bare):.1f}x")
    print(f"robodyn check, first run (parsing all)            {cold:6.2f} s")


if __name__ == "__main__":
    main()
