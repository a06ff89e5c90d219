"""`robodyn excite` against the hand-written script a user would write, whole processes.

The script (`hand_written` below) solves the same problem the way the papers and
FIGAROH's examples do: the Fourier family of Swevers et al. (q̇ and q̈ zero at both ends),
20 samples per period of the highest harmonic, Pinocchio's `computeJointTorqueRegressor`
with each joint's rotor inertia, viscous and Coulomb columns, base columns by pivoted QR,
the condition number of the column-scaled base regressor minimised by scipy's SLSQP from
the best of 20 random sets (its gradient by scipy's finite differences), the position
and velocity limits less 10 % as linear constraints on the samples; then the trajectory
written at 100 Hz as CSV. robodyn does more: effort limits, a pose the drives can hold,
the collision check, the summary.

Each robot at excite's defaults (10 s, 5 harmonics) runs as fresh processes, interleaved;
printed: the median wall times, robodyn / hand-written, and each side's κ. No test times
this (tests/e2e/test_excite_benchmark.py checks the script's κ is robodyn's).

    python benchmarks/excite.py [--repeats 3] [--robots ur5,solo12]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from _common import corpus_dir, installed_environment, median, robodyn_executable, run_process

ROBOTS = {"ur5": "ur_description/urdf/ur5_robot.urdf",
          "solo12": "solo_description/robots/solo12.urdf"}
HARMONICS, DURATION, RATE, MARGIN, STARTS = 5, 10.0, 100.0, 0.1, 20


def basis(t: np.ndarray, harmonics: int, frequency: float) -> tuple[np.ndarray, ...]:
    """P, V, A (M, 2K − 1): q = P x, the first harmonic fixed by q̇(0) = q̈(0) = 0."""
    w = 2 * np.pi * frequency
    t = t[:, None]
    k = np.arange(2, harmonics + 1)[None, :]
    s1, c1, sk, ck = np.sin(w * t), np.cos(w * t), np.sin(w * k * t), np.cos(w * k * t)
    one, zero = np.ones_like(t), np.zeros_like(t)
    return (np.hstack([one, sk / (w * k) - s1 / w, -ck / (w * k) + k * c1 / w]),
            np.hstack([zero, ck - c1, sk - k * s1]),
            np.hstack([zero, -w * k * sk + w * s1, w * k * ck - k * w * c1]))


def regressor(model, data, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    """(M·n, 10 bodies + 3n): Pinocchio's regressor per sample, then rotor inertia,
    viscous and Coulomb columns (a model whose joints are all 1-DoF, in order)."""
    import pinocchio as pin

    M, n = q.shape
    rows = np.zeros((M, n, 10 * (model.njoints - 1) + 3 * n))
    for i in range(M):
        rows[i, :, :-3 * n] = pin.computeJointTorqueRegressor(model, data, q[i], qd[i], qdd[i])
    eye = np.eye(n)
    rows[:, :, -3 * n:] = np.concatenate([qdd[:, :, None] * eye, qd[:, :, None] * eye,
                                          np.sign(qd)[:, :, None] * eye], axis=2)
    return rows.reshape(M * n, -1)


def kappa(W: np.ndarray) -> float:
    """The condition number of W with unit columns."""
    sigma = np.linalg.svd(W / np.linalg.norm(W, axis=0), compute_uv=False)
    return float(sigma[0] / sigma[-1])


def hand_written(urdf: str, out: str, seed: int = 0) -> float:
    """The script: optimise, write `out` (time and q, q̇, q̈ per joint), return κ."""
    import pinocchio as pin
    import scipy.linalg
    from scipy.optimize import minimize

    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    n = model.nv
    f = 1.0 / DURATION
    t = np.arange(round(DURATION * f * HARMONICS * 20)) / (f * HARMONICS * 20)
    P, V, A = basis(t, HARMONICS, f)
    p = P.shape[1]
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    middle, half = (lower + upper) / 2, (1 - MARGIN) * (upper - lower) / 2
    velocity = (1 - MARGIN) * model.velocityLimit
    rng = np.random.default_rng(seed)

    def states(x: np.ndarray) -> tuple[np.ndarray, ...]:
        x = x.reshape(n, p)
        return P @ x.T, V @ x.T, A @ x.T

    def random_start() -> np.ndarray:
        x = np.column_stack([middle, rng.standard_normal((n, p - 1))])
        q, qd, _ = states(x)
        swing = np.abs(q - middle).max(axis=0)
        scale = np.minimum(half / swing, velocity / np.abs(qd).max(axis=0))
        x[:, 1:] *= scale[:, None]
        return x.ravel()

    starts = [random_start() for _ in range(STARTS)]
    W = np.vstack([regressor(model, data, *states(x)) for x in starts[:3]])
    _, _, pivots = scipy.linalg.qr(W, mode="economic", pivoting=True)
    diagonal = np.abs(np.diag(scipy.linalg.qr(W[:, pivots], mode="r")[0]))
    columns = np.sort(pivots[:int((diagonal > 1e-8 * diagonal[0]).sum())])

    def objective(x: np.ndarray) -> float:
        return float(np.log(kappa(regressor(model, data, *states(x))[:, columns])))

    best = min(starts, key=objective)
    Q, R = np.kron(np.eye(n), P), np.kron(np.eye(n), V)  # row j·M + i: joint j at t_i
    rows = np.vstack([Q, -Q, R, -R])
    limits = np.concatenate([np.repeat(middle + half, len(t)),
                             np.repeat(half - middle, len(t)),
                             np.repeat(velocity, len(t)), np.repeat(velocity, len(t))])
    finite = np.isfinite(limits)
    rows, limits = rows[finite], limits[finite]
    answer = minimize(objective, best, method="SLSQP",
                      constraints=[{"type": "ineq", "fun": lambda x: limits - rows @ x,
                                    "jac": lambda x: -rows}],
                      options={"maxiter": 60, "ftol": 1e-4})
    x = answer.x if objective(answer.x) < objective(best) else best
    rows_t = np.arange(int(DURATION * RATE) + 1) / RATE
    Pt, Vt, At = basis(rows_t, HARMONICS, f)
    xs = x.reshape(n, p)
    table = np.column_stack([rows_t, Pt @ xs.T, Vt @ xs.T, At @ xs.T])
    np.savetxt(out, table, delimiter=",", fmt="%.17g")
    return float(np.exp(objective(x)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--robots", default=",".join(ROBOTS))
    parser.add_argument("--hand-written", nargs=2, metavar=("URDF", "OUT"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.hand_written:
        print(f"condition number: {hand_written(*args.hand_written):g}")
        return
    folder = Path(tempfile.mkdtemp(prefix="robodyn-excite-"))
    try:
        for name in args.robots.split(","):
            urdf = str(corpus_dir() / ROBOTS[name])
            commands = {
                "robodyn": [robodyn_executable(), "excite", urdf, "-o", str(folder / "r.csv")],
                "hand-written": [sys.executable, __file__, "--hand-written", urdf,
                                 str(folder / "h.csv")]}
            said = {label: _condition(argv) for label, argv in commands.items()}
            times: dict[str, list[float]] = {label: [] for label in commands}
            for _ in range(args.repeats):
                for label, argv in commands.items():
                    times[label].append(run_process(argv)[0])
            mine, theirs = median(times["robodyn"]), median(times["hand-written"])
            print(f"{name}: robodyn {mine:.2f} s (κ {said['robodyn']}), hand-written "
                  f"{theirs:.2f} s (κ {said['hand-written']}): {mine / theirs:.2f}× "
                  f"({args.repeats} interleaved runs, load {os.getloadavg()[0]:.1f})")
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _condition(argv: list[str]) -> str:
    """The κ a command prints (its first run, unrecorded)."""
    done = subprocess.run(argv, capture_output=True, text=True, env=installed_environment(),
                          check=False)
    found = re.search(r"condition number: (\S+)", done.stdout + done.stderr)
    return found.group(1) if found else "?"


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    main()
