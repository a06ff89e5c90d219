"""Trajectory throughput and memory: `robodyn inverse --trajectory` on panda against two
hand-written scripts, at 1,000 and 1,000,000 rows.

"bare" is the straightforward script (numpy.loadtxt, an rnea loop, savetxt); "best" is
the fastest hand-written one (pyarrow's multi-threaded CSV reader, one rneaInParallel
call, pyarrow's writer). All run as fresh processes, interleaved, in this one invocation;
the ratios of the medians and the peak resident memory are printed, and the torques the
three wrote are compared. Goals: 1k rows within 1.2x bare; 1M rows within 0.8x best, and
peak memory under 300 MB at any length.

    python benchmarks/trajectory.py [--rows 1000 1000000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from _common import corpus_dir, interleaved, median, robodyn_executable

# panda has 8 user joints; its second finger follows the first (q9 = q8), which both
# scripts write out by hand: the finger's torque is the sum of the two fingers'
BARE = """
import sys
import numpy as np
import pinocchio as pin
model = pin.buildModelFromUrdf(sys.argv[1])
data = model.createData()
table = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
n = 8
tau = np.empty((len(table), n))
for i, row in enumerate(table):
    q, v, a = (np.r_[row[1 + k * n:1 + (k + 1) * n], row[k * n + n]] for k in range(3))
    full = pin.rnea(model, data, q, v, a)
    tau[i] = full[:n]
    tau[i, -1] += full[n]
header = "t," + ",".join(f"tau_{j}" for j in range(n))
np.savetxt(sys.argv[3], np.column_stack([table[:, 0], tau]), delimiter=",", header=header,
           comments="")
"""
BEST = """
import sys
import numpy as np
import pinocchio as pin
import pyarrow as pa
import pyarrow.csv as pacsv
model = pin.buildModelFromUrdf(sys.argv[1])
table = pacsv.read_csv(sys.argv[2])
n = 8
def block(prefix):
    values = [table.column(f"{prefix}_{j}").to_numpy() for j in sys.argv[4].split(",")]
    return np.asfortranarray(np.vstack([*values, values[-1]]))
q, v, a = block("q"), block("qd"), block("qdd")
pool = pin.ModelPool(model, 2)
full = np.asarray(pin.rneaInParallel(2, pool, q, v, a))
tau = full[:n].T.copy()
tau[:, -1] += full[n]
out = pa.table({"t": table.column("t"), **{f"tau_{j}": tau[:, j] for j in range(n)}})
pacsv.write_csv(out, sys.argv[3])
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


def one(rows: int, repeats: int, folder: Path) -> None:
    urdf = str(corpus_dir() / "panda_description" / "urdf" / "panda.urdf")
    trajectory = folder / f"trajectory-{rows}.csv"
    # written by a child: a parent grown to hold the rows would pass its peak memory on
    # to every process it starts (Linux keeps ru_maxrss across exec)
    subprocess.run([sys.executable, __file__, "--write", str(trajectory), str(rows)],
                   check=True)
    out = {name: folder / f"tau-{name}-{rows}.csv" for name in ("bare", "best", "robodyn")}
    runs = interleaved({
        "bare": [sys.executable, "-c", BARE, urdf, str(trajectory), str(out["bare"])],
        "best": [sys.executable, "-c", BEST, urdf, str(trajectory), str(out["best"]),
                 ",".join(JOINTS)],
        "robodyn": [robodyn_executable(), "inverse", urdf, "--trajectory", str(trajectory),
                    "--output", str(out["robodyn"]), "--no-friction", "--format", "json"],
    }, repeats)
    ours = np.loadtxt(out["robodyn"], delimiter=",", skiprows=1)
    print(f"{rows} rows x {1 + 3 * len(JOINTS)} columns, panda")
    for name in ("bare", "best"):
        theirs = np.loadtxt(out[name], delimiter=",", skiprows=1)
        difference = np.abs(ours[:, 1:] - theirs[:, 1:]).max() / np.abs(theirs).max()
        print(f"  {name:8s} median {median([t for t, _ in runs[name]]):7.3f} s, peak "
              f"{max(m for _, m in runs[name]):6.0f} MB (torques agree to {difference:.1e})")
    mine = median([t for t, _ in runs["robodyn"]])
    print(f"  robodyn  median {mine:7.3f} s, peak {max(m for _, m in runs['robodyn']):6.0f} MB"
          f"   ratio {mine / median([t for t, _ in runs['bare']]):.2f}x bare, "
          f"{mine / median([t for t, _ in runs['best']]):.2f}x best")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, nargs="+", default=[1000, 1_000_000])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--write", nargs=2, metavar=("FILE", "ROWS"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write:
        write_trajectory(Path(args.write[0]), int(args.write[1]))
        return
    folder = Path(tempfile.mkdtemp(prefix="robodyn-bench-"))
    try:
        for rows in args.rows:
            one(rows, args.repeats, folder)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
