"""FIGAROH 1.0.2 on a robodyn run, for benchmarks/identify.py: run with the python of a
venv that has FIGAROH (never robodyn's own), e.g.

    python -m venv /work/scratch/figaroh-venv
    /work/scratch/figaroh-venv/bin/pip install figaroh==1.0.2
    /work/scratch/figaroh-venv/bin/python benchmarks/identify_figaroh.py URDF RUN OUT.npz WINDOW

What FIGAROH does here, by its own functions: the regressor with viscous/static friction,
actuator inertia and offset columns (`tools.regressor.build_regressor_basic`), the zero
columns' removal, QR base parameters and least squares (`identification.physical_fit.
build_problem`: its double QR and lstsq), weighted least squares (rows by 1/σ_j, σ_j
from the OLS residual per joint, as FIGAROH's own WLS), and its physically consistent fit
(`solve_direct_effort_fit`: a pseudo-inertia LMI per link, masses bounded, friction and
armature unconstrained, pulled toward the URDF with its default weight, picos + cvxopt).
Its input is the same run, on the same first 70 % robodyn fits, with q̈ from the recorded
q̇ by the same Savitzky–Golay window (so the estimators, not the filters, are compared).
Writes OUT.npz: `wls` and `lmi` (robodyn's parameter layout, `lmi` empty when the SDP
failed) and `status`, and the weighted problem the LMI fit solves (`R`, `Qt_tau`,
`coord_scale`, `prior`, `names`: FIGAROH's order) for `bounded_lmi`, which the benchmark
runs in robodyn's environment. cyipopt (FIGAROH's trajectory optimisation) is not used.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from types import SimpleNamespace

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from identify import HOLDOUT, savgol_rate, window_samples

KEYS = ["m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz"]
EXTRAS = ["fv", "fs", "ia", "off"]  # FIGAROH's column blocks, in its order


def read(path: str, joints: list[str]) -> tuple[np.ndarray, ...]:
    """t, q, q̇, τ of a CSV run (pandas, which FIGAROH brings)."""
    import pandas as pd

    frame = pd.read_csv(path)
    blocks = [frame[[f"{p}_{j}" for j in joints]].to_numpy(float) for p in ("q", "qd", "tau")]
    return (frame["t"].to_numpy(float), *blocks)


def to_layout(theta: np.ndarray, nv: int) -> np.ndarray:
    """FIGAROH's parameter vector (10 per body, then fv, fs, ia, off blocks) in robodyn's
    layout (10 per body, then viscous, Coulomb, armature per joint, then offsets)."""
    inertial = theta[:10 * nv]
    fv, fs, ia, off = (theta[10 * nv + k * nv:10 * nv + (k + 1) * nv] for k in range(4))
    return np.concatenate([inertial, np.column_stack([fv, fs, ia]).ravel(), off])


def main() -> None:
    import pinocchio as pin
    from figaroh.identification.physical_fit import build_problem, solve_direct_effort_fit
    from figaroh.tools.regressor import build_regressor_basic

    urdf, run, out, window = sys.argv[1:5]
    model = pin.buildModelFromUrdf(urdf)
    joints = [model.names[i] for i in range(1, model.njoints)]
    nv = model.nv
    t, q, qd, tau = read(run, joints)
    qdd = savgol_rate(qd, window_samples(t, float(window)), float(np.median(np.diff(t))))
    cut = round(len(t) * (1 - HOLDOUT))
    robot = SimpleNamespace(model=model, data=model.createData())
    config = {"has_friction": True, "has_actuator_inertia": True, "has_joint_offset": True,
              "is_joint_torques": True, "act_idxv": list(range(nv))}
    Y = build_regressor_basic(robot, q[:cut], qd[:cut], qdd[:cut], config)  # rows j·N + i
    target = tau[:cut].T.ravel()
    names = [f"{k}_{j}" for j in joints for k in KEYS] + [f"{e}_{j}" for e in EXTRAS
                                                           for j in joints]
    prior = np.concatenate([*(np.asarray(model.inertias[i].toDynamicParameters())
                              for i in range(1, model.njoints)),
                            np.asarray(model.damping), np.asarray(model.friction),
                            np.asarray(model.armature), np.zeros(nv)])
    ols = build_problem(Y, target, names, joints, prior=prior)
    fitted = Y[:, list(ols.base_indices)] @ ols.phi_ols
    residual = (target - fitted).reshape(nv, cut)
    sigma = np.sqrt((residual**2).sum(axis=1) / (cut - len(ols.base_indices) / nv))
    weights = np.repeat(1.0 / sigma, cut)
    wls = build_problem(Y, target, names, joints, prior=prior, row_weight=weights)
    theta = np.zeros(len(names))
    theta[list(wls.base_indices)] = wls.phi_ols
    record = solve_direct_effort_fit(wls, solver="cvxopt")
    status = (f"direct LMI fit: {record.solver_status}, accepted {record.accepted}"
              + (f" ({record.exception})" if record.exception else ""))
    lmi = np.array([]) if record.theta is None else to_layout(record.theta, nv)
    np.savez(out, wls=to_layout(theta, nv), lmi=lmi, status=status, R=wls.R,
             Qt_tau=wls.Qt_tau, coord_scale=wls.coord_scale, prior=wls.theta_prior,
             names=np.array(wls.params_std))


def bounded_lmi(saved: object, nv: int) -> np.ndarray:
    """FIGAROH's direct LMI fit with its viscous, Coulomb and armature values bounded
    ≥ 0 (robodyn's layout): its objective ‖R θ − Qᵀτ_w‖² + 1e-6 ‖z‖², θ = θ₀ + D z,
    each link's pseudo-inertia ⪰ 0 and mass ≥ 1e-6 (`physical_fit._solve_core`,
    "direct", PhysicalPolicy's defaults), rebuilt in cvxpy and solved by Clarabel: cvxopt
    stops with a math domain error on the real run's bounded problem. Without the bounds
    the rebuild gives FIGAROH's own solution (the held-out RMS to 0.1 %). Run with
    robodyn's python (cvxpy), from `saved` = the npz `main` wrote.
    """
    import cvxpy as cp

    names = [str(n) for n in saved["names"]]  # type: ignore[index]
    prior, scale = np.asarray(saved["prior"]), np.asarray(saved["coord_scale"])  # type: ignore[index]
    R, target = np.asarray(saved["R"]), np.asarray(saved["Qt_tau"]).ravel()  # type: ignore[index]
    z = cp.Variable(len(names))
    theta = prior + cp.multiply(scale, z)
    constraints = []
    for k in range(nv):
        at = [10 * k + i for i in range(10)]  # FIGAROH's KEYS order, as robodyn's
        m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = (theta[i] for i in at)
        half = 0.5 * (ixx + iyy + izz)
        constraints += [m >= 1e-6, cp.bmat([[half - ixx, -ixy, -ixz, hx],
                                            [-ixy, half - iyy, -iyz, hy],
                                            [-ixz, -iyz, half - izz, hz],
                                            [hx, hy, hz, m]]) >> 0]
    bounded = [i for i, n in enumerate(names) if n.split("_")[0] in ("fv", "fs", "ia")]
    constraints.append(theta[bounded] >= 0)
    residual = (R * scale) @ z + (R @ prior - target)
    problem = cp.Problem(cp.Minimize(cp.sum_squares(residual) + 1e-6 * cp.sum_squares(z)),
                         constraints)
    problem.solve(solver="CLARABEL")
    if z.value is None:
        return np.array([])
    values = prior + scale * np.asarray(z.value)
    values[bounded] = np.maximum(values[bounded], 0.0)  # the solver's −1e-12 of a bound
    return to_layout(values, nv)


if __name__ == "__main__":
    main()
