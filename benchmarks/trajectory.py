"""Trajectory throughput: `robodyn inverse --trajectory` vs loadtxt + rnea loop + savetxt.

Writes a 100,000-row panda trajectory (t, q, qd, qdd of its 8 joints), then times,
as fresh processes interleaved in this one invocation, robodyn and a bare script that
does the same job by hand. Goal: robodyn in at most half the bare script's time.
Also checks that both wrote the same torques.

    python benchmarks/trajectory.py [--rows 100000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
from _common import corpus_dir, median, robodyn_executable, time_process

BARE = """
import sys
import numpy as np
import pinocchio as pin
model = pin.buildModelFromXML(open(sys.argv[1]).read(), True)
data = model.createData()
table = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
n = model.nv
tau = np.empty((len(table), n))
for i, row in enumerate(table):
    tau[i] = pin.rnea(model, data, row[1:1 + n], row[1 + n:1 + 2 * n], row[1 + 2 * n:])
header = "t," + ",".join(f"tau_{j}" for j in range(n))
np.savetxt(sys.argv[3], np.column_stack([table[:, 0], tau]), delimiter=",", header=header,
           comments="")
"""

JOINTS = [f"panda_joint{i}" for i in range(1, 8)] + ["panda_finger_joint1"]


def write_trajectory(path: Path, rows: int) -> None:
    """A smooth panda motion with exact derivatives, as CSV."""
    t = np.linspace(0.0, rows * 1e-3, rows)
    phase = np.arange(len(JOINTS))[None, :]
    amplitude = np.array([0.8] * 7 + [0.01])[None, :]
    omega = 1.0 + 0.3 * phase
    q = amplitude * np.sin(omega * t[:, None] + phase) + np.array([0, 0, 0, -1.5, 0, 1.5, 0,
                                                                   0.02])
    qd = amplitude * omega * np.cos(omega * t[:, None] + phase)
    qdd = -amplitude * omega**2 * np.sin(omega * t[:, None] + phase)
    header = ",".join(["t"] + [f"{p}_{j}" for p in ("q", "qd", "qdd") for j in JOINTS])
    np.savetxt(path, np.column_stack([t, q, qd, qdd]), delimiter=",", header=header,
               comments="", fmt="%.17g")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    urdf = str(corpus_dir() / "panda_description" / "urdf" / "panda.urdf")
    robodyn = robodyn_executable()
    folder = Path(tempfile.mkdtemp(prefix="robodyn-bench-"))
    env = {**os.environ, "ROBODYN_CACHE_DIR": str(folder / "cache")}
    trajectory = folder / "trajectory.csv"
    write_trajectory(trajectory, args.rows)
    ours_out, bare_out = folder / "tau_robodyn.csv", folder / "tau_bare.csv"
    command = [robodyn, "inverse", urdf, "--trajectory", str(trajectory), "--output",
               str(ours_out), "--no-friction"]
    time_process(command, 1, env)  # warm the description cache
    ours, bare = [], []
    for _ in range(args.repeats):
        ours += time_process(command, 1, env)
        bare += time_process([sys.executable, "-c", BARE, urdf, str(trajectory),
                              str(bare_out)], 1)
    a = np.loadtxt(ours_out, delimiter=",", skiprows=1)
    b = np.loadtxt(bare_out, delimiter=",", skiprows=1)
    difference = np.abs(a - b).max() / np.abs(b).max()
    shutil.rmtree(folder, ignore_errors=True)
    print(f"{args.rows} rows x {1 + 3 * len(JOINTS)} columns, panda")
    print(f"bare loadtxt + rnea loop + savetxt  median {median(bare):6.3f} s")
    print(f"robodyn inverse --trajectory        median {median(ours):6.3f} s   "
          f"ratio {median(ours) / median(bare):.2f}x (best runs: {min(ours) / min(bare):.2f}x)")
    print(f"largest relative difference of the torques written: {difference:.1e}")


if __name__ == "__main__":
    main()
