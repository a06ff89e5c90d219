"""The real run of benchmarks/identify.py --real: the Franka Emika Panda excitation run
of Gaz et al. (RA-L 2019), read from a local checkout of their repository
(github.com/marcocognetti/FrankaEmikaPandaDynModel, GPL-3.0: its data are not copied
into robodyn; this script converts them where they are).

matlab/data/Exciting_Traj/Trajectory_1/rbt_log/ holds the robot's log: 20,544 samples
over 21 s at irregular steps (~1 kHz), per sample 7 joint positions [rad], measured
velocities [rad/s] and measured joint torques [N·m], one number a line. They become
`panda_gaz_trajectory1.csv` (t, q_panda_joint<i>, qd_…, tau_…), which robodyn reads as
any run; the model is example-robot-data's panda (fingers fixed, as in the synthetic
benchmark: the log has no finger joints).

    python benchmarks/identify_real.py CHECKOUT OUT.csv   # just the conversion
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

LOG = "matlab/data/Exciting_Traj/Trajectory_1/rbt_log"
JOINTS = [f"panda_joint{i}" for i in range(1, 8)]


def column(checkout: Path, name: str) -> np.ndarray:
    """One log file as numbers (from the work tree, else from git's HEAD)."""
    path = checkout / LOG / f"exciting_traj_{name}.txt"
    if path.exists():
        text = path.read_text()
    else:  # a bare mirror: read the blob
        text = subprocess.run(["git", "--git-dir", str(checkout), "show",
                               f"HEAD:{LOG}/exciting_traj_{name}.txt"], check=True,
                              capture_output=True, text=True).stdout
    return np.array(text.split(), dtype=float)


def convert(checkout: Path, out: Path) -> Path:
    """The log as a robodyn run table."""
    t = column(checkout, "time")
    q, qd, tau = (column(checkout, k).reshape(len(t), 7)
                  for k in ("positions", "velocity", "torques"))
    header = ",".join(["t"] + [f"{p}_{j}" for p in ("q", "qd", "tau") for j in JOINTS])
    np.savetxt(out, np.column_stack([t, q, qd, tau]), delimiter=",", header=header,
               comments="", fmt="%.9g")
    return out


def real(args: object, folder: Path, figaroh: str | None) -> None:
    """robodyn, the hand-written WLS and FIGAROH on the real run: held-out (last 30 %)
    RMS of measured less predicted torque per joint, physicality, wall time."""
    import identify as bench
    import pinocchio as pin

    run = convert(Path(args.real), folder / "panda_gaz_trajectory1.csv")  # type: ignore[attr-defined]
    urdf = folder / "nominal.urdf"
    urdf.write_text(bench.nominal_text())
    nominal = pin.buildModelFromUrdf(str(urdf))
    argv = bench.commands(folder, urdf, run, 0.05, figaroh)
    seconds = {"robodyn": bench.timed(argv["robodyn"])}
    window = bench.chosen_window(folder / "summary.json")
    argv = bench.commands(folder, urdf, run, window, figaroh)
    for name in argv:
        if name != "robodyn":
            seconds[name] = bench.timed(argv[name])
    t, columns = bench.read_run(str(run))
    q, qd, tau = (np.column_stack([columns[f"{p}_{j}"] for j in JOINTS])
                  for p in ("q", "qd", "tau"))
    steps = np.diff(t)
    print(f"real: Gaz et al. 2019 Panda, Trajectory_1: {len(t)} samples, {t[-1] - t[0]:.1f} s, "
          f"steps {steps.min() * 1e3:.2g}–{steps.max() * 1e3:.2g} ms")
    print("  " + ", ".join(f"{k} {v:.2f} s" for k, v in seconds.items())
          + f"; ratio robodyn / hand-written {seconds['robodyn'] / seconds['hand-written']:.2f}x"
          f" (single runs); q̈ window {window * 1e3:.3g} ms")
    # the held-out part as robodyn reads it: recorded times, the same q̈ fit
    h = float(np.median(steps))
    qdd = bench.savgol_rate(qd, bench.window_samples(t, window), h)
    cut = round(len(t) * (1 - bench.HOLDOUT))
    Y = bench.regressor(nominal, q[cut:], qd[cut:], qdd[cut:])
    results = bench.evaluate(folder, nominal, None, None)
    before = bench.parameters(nominal, np.asarray(nominal.damping),
                              np.asarray(nominal.friction), np.zeros(7), np.zeros(7))
    results = {"URDF (before)": {"x": before}, **results}
    for entry in results.values():
        if "x" in entry:
            entry["rms"] = np.sqrt(np.mean((Y @ np.asarray(entry["x"]) - tau[cut:]) ** 2,
                                           axis=0))
    bench.report(results, nominal, JOINTS,
                 "held-out (last 30 %) RMS of measured less predicted torque")


def main() -> None:
    convert(Path(sys.argv[1]), Path(sys.argv[2]) if len(sys.argv) > 2
            else Path(tempfile.gettempdir()) / "panda_gaz_trajectory1.csv")


if __name__ == "__main__":
    main()
