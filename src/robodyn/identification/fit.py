"""The fits: per-joint noise, and the physically consistent parameters as an SDP.

1. Ordinary least squares on the base columns gives each joint's residual; its RMS
   (with the degrees of freedom the fit used shared among the joints) is that joint's
   noise σ_j, and every row is then weighted by 1/σ_j (and slow rows down, see
   `regressor.row_weights`): weighted least squares, where each joint's noise counts
   once.
2. The physically consistent fit minimises

       ‖W (Y x − τ)‖² + λ ‖(x − x₀) / s‖²

   over all parameters x, subject to: for each body, the 4×4 pseudo-inertia of the
   child link's own part (the body less the fixed links it carries, `merge`) ⪰ ε·1 with
   ε = 1e-3 of the smallest eigenvalue of its URDF pseudo-inertia (masses > 0 follow),
   and armature, viscous and Coulomb friction ≥ 0. x₀ is the URDF's own parameters (the
   CAD prior; offsets 0) and s each parameter's size (`parameter_scale`). The prior's
   strength is fixed, λ = 1: with the data term in units of the noise variance, it is a
   Gaussian prior whose standard deviation is each parameter's own size (100 %), as
   strong as one sample of one joint per parameter — far weaker than the data wherever
   the run determines a parameter, and what keeps the combinations it cannot see at the
   URDF's values. The data term is first reduced to its P×P triangular factor (QR), so
   the SDP's size does not grow with the run. Clarabel solves it, SCS if Clarabel fails.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robodyn.errors import ModelError
from robodyn.identification.merge import pseudo_inertia
from robodyn.identification.regressor import JOINT_PARAMETERS, Layout

PRIOR_WEIGHT = 1.0  # λ: the prior's standard deviation is each parameter's size
MARGIN_SHARE = 1e-3  # ε: this share of the URDF pseudo-inertia's smallest eigenvalue
SMALLEST_MARGIN = 1e-9  # ε when the URDF body is not itself consistent


def parameter_scale(where: Layout, prior: np.ndarray, tau_rms: np.ndarray,
                    qd_rms: np.ndarray, qdd_rms: np.ndarray, order: list[int]) -> np.ndarray:
    """Each parameter's size: the scale of its prior and of its standard error test.

    A body's mass is its URDF mass (at least 1 % of the mean body mass), its first
    moments m·L and its inertias m·L² with L its URDF radius of gyration (at least 5 cm);
    a joint's friction and armature are what would explain all of its torque alone:
    RMS τ / RMS q̇, RMS τ, RMS τ / RMS q̈; an offset RMS τ.

    Args:
        tau_rms, qd_rms, qdd_rms: per user joint, the run's RMS torque, speed and
            acceleration.
        order: per model joint in `where.joints`, its driver's user-joint index.
    """
    scale = np.ones(where.size)
    bodies = len(where.bodies)
    masses = np.array([prior[10 * k] for k in range(bodies)])
    floor = 0.01 * max(float(masses.mean()) if bodies else 1.0, 1e-3)
    for k in range(bodies):
        phi = prior[where.body_slice(k)]
        mass = max(phi[0], floor)
        trace = phi[4] + phi[6] + phi[9]
        radius = max(np.sqrt(max(trace, 0.0) / (2.0 * mass)), 0.05)
        scale[where.body_slice(k)] = [mass] + [mass * radius] * 3 + [mass * radius**2] * 6
    for j, user in enumerate(order):
        tau, qd, qdd = (max(float(tau_rms[user]), 1e-3), max(float(qd_rms[user]), 1e-3),
                        max(float(qdd_rms[user]), 1e-3))
        for kind, value in zip(JOINT_PARAMETERS, (tau / qd, tau, tau / qdd), strict=True):
            scale[where.joint_column(kind, j)] = value
    if where.offsets:
        for j in range(len(where.user_joints)):
            scale[where.offset_column(j)] = max(float(tau_rms[j]), 1e-3)
    return scale


def joint_noise(residual: np.ndarray, used: int, tau_rms: np.ndarray) -> np.ndarray:
    """Per joint noise σ_j from a least-squares residual (N, n), the fit's `used`
    degrees of freedom shared among the joints; at least 1e-6 of the joint's RMS torque
    (noise-free data would otherwise weigh rows by 1e12 and the solver lose digits)."""
    samples, joints = residual.shape
    dof = max(samples - used / max(joints, 1), 1.0)
    sigma = np.sqrt((residual**2).sum(axis=0) / dof)
    return np.maximum(sigma, np.maximum(1e-6 * np.asarray(tau_rms), 1e-9))


def reduce_data(normal: tuple[np.ndarray, np.ndarray, float]
                ) -> tuple[np.ndarray, np.ndarray, float]:
    """‖Y x − τ‖² as ‖R x − z‖² + rest, from the normal equations (YᵀY = RᵀR by its
    eigendecomposition, the null directions left out)."""
    A, b, tt = normal
    values, vectors = np.linalg.eigh(A)
    keep = values > 1e-13 * max(float(values[-1]), 1e-300)
    root = np.sqrt(values[keep])
    R = root[:, None] * vectors[:, keep].T
    z = (vectors[:, keep].T @ b) / root
    return R, z, max(tt - float(z @ z), 0.0)


@dataclass(frozen=True)
class ConsistentFit:
    """The physically consistent parameters.

    Attributes:
        x: all parameters (the regressor's layout).
        solver: "CLARABEL" or "SCS".
        margins: per body, ε of its pseudo-inertia constraint.
        least_eigenvalues: per body, the smallest eigenvalue of the fitted link's
            pseudo-inertia.
    """

    x: np.ndarray
    solver: str
    margins: np.ndarray
    least_eigenvalues: np.ndarray


def body_margins(prior: np.ndarray, carried: np.ndarray, where: Layout) -> np.ndarray:
    """ε per body: a share of its URDF link's smallest pseudo-inertia eigenvalue."""
    margins = np.empty(len(where.bodies))
    for k in range(len(where.bodies)):
        least = float(np.linalg.eigvalsh(pseudo_inertia(prior[where.body_slice(k)]
                                                        - carried[k]))[0])
        margins[k] = max(MARGIN_SHARE * least, SMALLEST_MARGIN)
    return margins


def consistent_fit(R: np.ndarray, z: np.ndarray, prior: np.ndarray, scale: np.ndarray,
                   carried: np.ndarray, where: Layout,
                   weight: float = PRIOR_WEIGHT) -> ConsistentFit:
    """The SDP: least squares with the CAD prior, each link's pseudo-inertia ≻ ε·1,
    friction and armature ≥ 0.

    Raises:
        ModelError: neither Clarabel nor SCS solves it.
    """
    import cvxpy as cp

    size = where.size
    margins = body_margins(prior, carried, where)
    # unknowns in units of their sizes, so the solver sees numbers near 1
    u = cp.Variable(size)
    x = cp.multiply(scale, u)
    u0 = prior / scale
    objective = cp.sum_squares((R * scale) @ u - z) + weight * cp.sum_squares(u - u0)
    constraints = []
    for k in range(len(where.bodies)):
        s = where.body_slice(k)
        phi = [x[s.start + i] - carried[k][i] for i in range(10)]
        m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = phi
        half = 0.5 * (ixx + iyy + izz)
        J = cp.bmat([[half - ixx, -ixy, -ixz, hx],
                     [-ixy, half - iyy, -iyz, hy],
                     [-ixz, -iyz, half - izz, hz],
                     [hx, hy, hz, m]])
        constraints.append(J - margins[k] * np.eye(4) >> 0)
    for j in range(len(where.joints)):
        for kind in JOINT_PARAMETERS:
            constraints.append(u[where.joint_column(kind, j)] >= 0)
    problem = cp.Problem(cp.Minimize(objective), constraints)
    solved = None
    for solver in ("CLARABEL", "SCS"):
        try:
            problem.solve(solver=solver)
        except (cp.SolverError, ValueError):
            continue
        if problem.status in ("optimal", "optimal_inaccurate") and u.value is not None:
            solved = solver
            break
    if solved is None:
        raise ModelError(f"the physically consistent fit failed: {problem.status}",
                         "report this run: neither Clarabel nor SCS solved it")
    values = np.asarray(u.value) * scale
    for j in range(len(where.joints)):  # the solver's −1e-12 of a zero bound
        for kind in JOINT_PARAMETERS:
            column = where.joint_column(kind, j)
            values[column] = max(values[column], 0.0)
    least = np.array([np.linalg.eigvalsh(pseudo_inertia(values[where.body_slice(k)]
                                                        - carried[k]))[0]
                      for k in range(len(where.bodies))])
    return ConsistentFit(values, solved, margins, least)
