"""One-off calculation start-up: `robodyn gravity` on panda vs a bare Pinocchio script.

Both run as fresh processes, interleaved, in this one invocation; the ratio of the
medians is what matters (goal: within 1.5×). robodyn's first run parses the URDF with
yourdfpy and caches the description; later runs read the cache.

    python benchmarks/startup.py [--repeats 15]
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile

from _common import corpus_dir, median, robodyn_executable, time_process

Q = "0 -0.785 0 -2.356 0 1.571 0.785 0.02"
BARE = """
import sys
import numpy as np
import pinocchio as pin
model = pin.buildModelFromXML(open(sys.argv[1]).read(), True)
data = model.createData()
q = np.array([float(v) for v in sys.argv[2].split()])
print(pin.computeGeneralizedGravity(model, data, q))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    urdf = str(corpus_dir() / "panda_description" / "urdf" / "panda.urdf")
    robodyn = robodyn_executable()
    cache = tempfile.mkdtemp(prefix="robodyn-bench-")
    env = {**os.environ, "ROBODYN_CACHE_DIR": cache}
    command = [robodyn, "gravity", urdf, "--q", Q]
    cold = time_process(command, 1, env)[0]
    ours, bare = [], []
    for _ in range(args.repeats):
        ours += time_process(command, 1, env)
        bare += time_process([sys.executable, "-c", BARE, urdf, Q], 1)
    json_times = time_process([*command, "--format", "json"], args.repeats, env)
    shutil.rmtree(cache, ignore_errors=True)
    print(f"bare Pinocchio script        median {median(bare) * 1e3:7.1f} ms")
    print(f"robodyn gravity (table)      median {median(ours) * 1e3:7.1f} ms   "
          f"ratio {median(ours) / median(bare):.2f}x (best runs: {min(ours) / min(bare):.2f}x)")
    print(f"robodyn gravity (json)       median {median(json_times) * 1e3:7.1f} ms   "
          f"ratio {median(json_times) / median(bare):.2f}x")
    print(f"robodyn first run (no cache)        {cold * 1e3:7.1f} ms   "
          f"ratio {cold / median(bare):.2f}x (yourdfpy import, once per file version)")


if __name__ == "__main__":
    main()
