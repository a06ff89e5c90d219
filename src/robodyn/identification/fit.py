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
   CAD prior; offsets 0) and s each parameter's size (`parameter_scale`). With the
   data term in units of the noise variance, λ is a Gaussian prior whose standard
   deviation is each parameter's size / √λ: λ = 1 weighs as one sample of one joint
   per parameter. λ is chosen (`choose_prior`) from `GRID_SIZE` values on a log scale,
   from 0.01 to the data's mean information per parameter (a prior as strong as the
   whole run), by the error on a validation split of the fitting data (every 4th of 20
   time blocks; the held-out part is never seen): the λ of least error; what the data
   cannot see stays at the URDF's values at every λ. The
   data enter as their P×P normal equations (summed per block), so the SDP's size does
   not grow with the run; it is a quadratic objective over PSD cones, solved by
   Clarabel's own interface (its constraints built once for the whole grid), by cvxpy
   with SCS if Clarabel fails. A solver's report of an inaccurate solution (Clarabel's
   AlmostSolved, SCS's optimal_inaccurate and cvxpy's warnings) becomes a note of the
   summary, never a raw warning on stderr.
"""

from __future__ import annotations

import warnings
from contextlib import suppress
from dataclasses import dataclass

import numpy as np

from robodyn.errors import ModelError
from robodyn.identification.base import Normal, summed
from robodyn.identification.merge import pseudo_inertia
from robodyn.identification.regressor import JOINT_PARAMETERS, Layout

PRIOR_WEIGHT = 1.0  # λ = 1: the prior's standard deviation is each parameter's size
GRID_SIZE = 6  # values of λ tried
WEAKEST_PRIOR = 0.01  # the weakest λ tried
STRONGEST_PRIOR_FLOOR = 100.0  # the strongest λ tried is at least this
VALIDATION_BLOCKS = 20  # the fitting data cut into this many blocks in time
VALIDATION_EVERY = 4  # every 4th block is the validation split (25 %)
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


def joint_noise(residual: np.ndarray, used: int, tau_rms: np.ndarray,
                counts: np.ndarray | None = None) -> np.ndarray:
    """Per joint noise σ_j from a least-squares residual (N, n), the fit's `used`
    degrees of freedom shared among the joints; at least 1e-6 of the joint's RMS torque
    (noise-free data would otherwise weigh rows by 1e12 and the solver lose digits).
    `counts`: each joint's number of measured samples (its residual is 0 elsewhere;
    default all N)."""
    samples, joints = residual.shape
    counts = np.full(joints, samples) if counts is None else np.asarray(counts)
    dof = np.maximum(counts - used / max(joints, 1), 1.0)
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
        notes: what the solver reported about an inaccurate solution (empty: none).
        margins: per body, ε of its pseudo-inertia constraint.
        least_eigenvalues: per body, the smallest eigenvalue of the fitted link's
            pseudo-inertia.
    """

    x: np.ndarray
    solver: str
    margins: np.ndarray
    least_eigenvalues: np.ndarray
    notes: tuple[str, ...] = ()


def body_margins(prior: np.ndarray, carried: np.ndarray, where: Layout) -> np.ndarray:
    """ε per body: a share of its URDF link's smallest pseudo-inertia eigenvalue."""
    margins = np.empty(len(where.bodies))
    for k in range(len(where.bodies)):
        least = float(np.linalg.eigvalsh(pseudo_inertia(prior[where.body_slice(k)]
                                                        - carried[k]))[0])
        margins[k] = max(MARGIN_SHARE * least, SMALLEST_MARGIN)
    return margins


def _svec_map() -> np.ndarray:
    """(10, 10): the 10 dynamic parameters → the pseudo-inertia's upper triangle, column
    by column, off-diagonal entries × √2 (Clarabel's PSD triangle)."""
    rows, columns = np.triu_indices(4)
    order = np.lexsort((rows, columns))  # column-major
    rows, columns = rows[order], columns[order]
    factor = np.where(rows == columns, 1.0, np.sqrt(2.0))
    out = np.empty((10, 10))
    for i in range(10):
        unit = np.zeros(10)
        unit[i] = 1.0
        out[:, i] = pseudo_inertia(unit)[rows, columns] * factor
    return out


class ConsistentProblem:
    """The SDP of one layout and prior, its constraints built once, solved for any data
    (the normal equations of the weighted regressor) and prior weight λ.

    minimise ‖W (Y x − τ)‖² + λ ‖(x − x₀)/s‖², in u = x/s (numbers near 1), as the
    quadratic program ½ uᵀ P u + qᵀ u with P = 2 (S YᵀW²Y S + λ·1) over each link's
    pseudo-inertia − ε·1 in the PSD cone and friction and armature ≥ 0, for Clarabel's
    own interface (milliseconds; the data enter as a P×P matrix, so the run's length
    does not matter). If Clarabel fails, cvxpy solves the same problem with SCS.

    `reports`: per solver report of an inaccurate solution, the λ it was given at, over
    every solve of the problem (the λ grid too); `notes` words them for the summary.
    """

    def __init__(self, prior: np.ndarray, scale: np.ndarray, carried: np.ndarray,
                 where: Layout) -> None:
        from scipy import sparse

        self.where, self.scale, self.carried, self.prior = where, scale, carried, prior
        self.reports: dict[str, list[float]] = {}
        self.margins = body_margins(prior, carried, where)
        size = where.size
        svec = _svec_map()
        rows, columns = np.triu_indices(4)
        order = np.lexsort((rows, columns))
        identity = (rows[order] == columns[order]).astype(float)  # svec of 1
        blocks, offsets = [], []
        for k in range(len(where.bodies)):
            s = where.body_slice(k)
            block = np.zeros((10, size))
            block[:, s] = -svec * scale[s]  # b − A u = svec(J(x) − J(carried) − ε·1)
            blocks.append(block)
            offsets.append(-(svec @ carried[k]) - self.margins[k] * identity)
        self.bounded = np.array([where.joint_column(kind, j) for j in range(len(where.joints))
                                 for kind in JOINT_PARAMETERS], dtype=int)
        bounds = np.zeros((self.bounded.size, size))
        bounds[np.arange(self.bounded.size), self.bounded] = -1.0
        self.A = sparse.csc_matrix(np.vstack([*blocks, bounds]))
        self.b = np.concatenate([*offsets, np.zeros(self.bounded.size)])
        self.bodies = len(where.bodies)

    def solve(self, normal: tuple[np.ndarray, np.ndarray, float],
              weight: float) -> ConsistentFit:
        """The consistent fit of the data `normal` (YᵀW²Y, YᵀW²τ, τᵀW²τ) with weight λ.

        Raises:
            ModelError: neither Clarabel nor SCS solves it.
        """
        values, said = self._clarabel(normal, weight)
        solved = "CLARABEL"
        if values is None:
            (values, said), solved = self._scs(normal, weight), "SCS"
        for report in said:
            self.reports.setdefault(report, []).append(weight)
        values = values * self.scale
        # the solver's −1e-12 of a zero bound
        values[self.bounded] = np.maximum(values[self.bounded], 0.0)
        where = self.where
        least = np.array([np.linalg.eigvalsh(pseudo_inertia(values[where.body_slice(k)]
                                                            - self.carried[k]))[0]
                          for k in range(len(where.bodies))])
        return ConsistentFit(values, solved, self.margins, least, tuple(said))

    @property
    def notes(self) -> list[str]:
        """One summary note per distinct solver report, with the λ it came at."""
        return [f"the SDP solver reports an inaccurate solution: {report} (at λ = "
                + ", ".join(f"{w:g}" for w in weights) + ")"
                for report, weights in self.reports.items()]

    def _clarabel(self, normal: tuple[np.ndarray, np.ndarray, float],
                  weight: float) -> tuple[np.ndarray | None, list[str]]:
        """u by Clarabel's own interface, or None when it does not solve; what it
        reports of an inaccurate solution.

        The data term is ‖w‖² with w = R S u − z (R the square root of YᵀW²Y): as
        cvxpy would pose it, so the quadratic's curvature is 1 and λ, and the run's
        condition number enters only as the square root in R.
        """
        import clarabel
        from scipy import sparse

        R, z, _ = reduce_data(normal)
        size, rank = self.where.size, len(z)
        P = sparse.diags(np.r_[np.full(size, 2.0 * weight), np.full(rank, 2.0)]).tocsc()
        q = np.r_[-2.0 * weight * self.prior / self.scale, np.zeros(rank)]
        data = sparse.hstack([sparse.csc_matrix(R * self.scale), -sparse.eye(rank)])
        constraints = sparse.hstack([self.A, sparse.csc_matrix((self.A.shape[0], rank))])
        A = sparse.vstack([data, constraints]).tocsc()
        b = np.r_[z, self.b]
        cones = [clarabel.ZeroConeT(rank), *[clarabel.PSDTriangleConeT(4)] * self.bodies]
        if self.bounded.size:
            cones.append(clarabel.NonnegativeConeT(self.bounded.size))
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = 1e-10
        try:
            solution = clarabel.DefaultSolver(P, q, A, b, cones, settings).solve()
        except (ValueError, RuntimeError):
            return None, []
        status = str(solution.status)
        if status not in ("Solved", "AlmostSolved"):
            return None, []
        said = [] if status == "Solved" else [f"Clarabel: status {status}"]
        return np.asarray(solution.x[:size], dtype=float), said

    def _scs(self, normal: tuple[np.ndarray, np.ndarray, float],
             weight: float) -> tuple[np.ndarray, list[str]]:
        """u by cvxpy with SCS (Clarabel failed), and what SCS and cvxpy report of an
        inaccurate solution (their warnings caught, not printed).

        Raises:
            ModelError: SCS fails too.
        """
        import cvxpy as cp

        R, z, _ = reduce_data(normal)
        where, scale, carried = self.where, self.scale, self.carried
        u = cp.Variable(where.size)
        x = cp.multiply(scale, u)
        objective = (cp.sum_squares((R * scale) @ u - z)
                     + weight * cp.sum_squares(u - self.prior / scale))
        constraints = []
        for k in range(len(where.bodies)):
            s = where.body_slice(k)
            m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = (x[s.start + i] - carried[k][i]
                                                           for i in range(10))
            half = 0.5 * (ixx + iyy + izz)
            J = cp.bmat([[half - ixx, -ixy, -ixz, hx], [-ixy, half - iyy, -iyz, hy],
                         [-ixz, -iyz, half - izz, hz], [hx, hy, hz, m]])
            constraints.append(J - self.margins[k] * np.eye(4) >> 0)
        if self.bounded.size:
            constraints.append(u[self.bounded] >= 0)
        problem = cp.Problem(cp.Minimize(objective), constraints)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            with suppress(cp.SolverError, ValueError):
                problem.solve(solver="SCS")
        if problem.status not in ("optimal", "optimal_inaccurate") or u.value is None:
            raise ModelError(f"the physically consistent fit failed: {problem.status}",
                             "report this run: neither Clarabel nor SCS solved it")
        said = [f"SCS: {' '.join(str(w.message).split())}" for w in caught]
        if problem.status == "optimal_inaccurate" and not said:
            said.append("SCS: status optimal_inaccurate")
        return np.asarray(u.value, dtype=float), list(dict.fromkeys(said))


def consistent_fit(normal: tuple[np.ndarray, np.ndarray, float], prior: np.ndarray,
                   scale: np.ndarray, carried: np.ndarray, where: Layout,
                   weight: float = PRIOR_WEIGHT) -> ConsistentFit:
    """The SDP solved once (see `ConsistentProblem`).

    Raises:
        ModelError: neither Clarabel nor SCS solves it.
    """
    return ConsistentProblem(prior, scale, carried, where).solve(normal, weight)


def validation_blocks(samples: int) -> tuple[np.ndarray, np.ndarray]:
    """The fitting data cut into `VALIDATION_BLOCKS` blocks in time (fewer for a short
    run, at least 2 samples each): their bounds (B + 1,) and whether each is in the
    validation split (every `VALIDATION_EVERY`-th, the rest trains)."""
    count = max(min(VALIDATION_BLOCKS, samples // 2), 1)
    bounds = (np.arange(count + 1) * samples) // count
    held = np.arange(count) % VALIDATION_EVERY == VALIDATION_EVERY - 1
    return bounds, held


@dataclass(frozen=True)
class PriorChoice:
    """How strong the prior is and how it was chosen.

    Attributes:
        weight: the λ chosen.
        grid: the λ tried.
        errors: per λ, the mean squared weighted residual on the validation split (in
            units of the noise variance: 1 is a fit at the noise).
        standard_error: the standard error of the least of them (over the blocks).
        rule: the rule in words.
    """

    weight: float
    grid: tuple[float, ...]
    errors: tuple[float, ...]
    standard_error: float
    rule: str


def choose_prior(problem: ConsistentProblem, grams: list[Normal], held: np.ndarray,
                 rows: np.ndarray, grid: tuple[float, ...] | None = None) -> PriorChoice:
    """λ by the error on the validation split of the fitting data.

    The SDP is solved on the training blocks for each λ of the grid; each fit's mean
    squared weighted residual is taken on every validation block (from that block's
    normal equations: xᵀAx − 2bᵀx + τᵀτ, no rows kept). The λ chosen is the one of least
    mean error. (Not the one-standard-error rule's largest λ within a standard error of
    the least: validation errors are dominated by the noise, so that rule picks priors as
    strong as the data and pulls what the data do determine toward the URDF by more than
    its standard error — tests/identification/test_uncertainty.py's coverage. What the
    data do not see stays at the URDF's values at every λ.)

    Args:
        grams: `gram` of each block's weighted rows; held: per block, whether it is
            in the validation split; rows: per block, its weighted rows.
        grid: the λ tried (default `prior_grid` of the training data).
    """
    train = summed([g for g, h in zip(grams, held, strict=True) if not h])
    checks = [(g, r) for g, h, r in zip(grams, held, rows, strict=True) if h]
    if not checks:
        return PriorChoice(PRIOR_WEIGHT, (PRIOR_WEIGHT,), (float("nan"),), 0.0,
                           "λ = 1: the run is too short to hold part of it out")
    grid = prior_grid(train, problem.scale) if grid is None else grid
    errors, spreads = [], []
    for weight in grid:
        x = problem.solve(train, weight).x
        per_block = np.array([max(float(x @ A @ x - 2 * b @ x + tt), 0.0) / max(count, 1)
                              for (A, b, tt), count in checks])
        errors.append(float(per_block.mean()))
        spreads.append(float(per_block.std(ddof=1) / np.sqrt(len(per_block)))
                       if len(per_block) > 1 else 0.0)
    best = int(np.argmin(errors))
    rule = (f"λ chosen from {len(grid)} values {grid[0]:.3g} … {grid[-1]:.3g} (log scale, "
            "up to the data's mean information per parameter) by the weighted error on a "
            f"validation split of the fitting data (every {VALIDATION_EVERY}th of "
            f"{len(held)} time blocks; the held-out part stays unseen): the λ of least "
            "error")
    return PriorChoice(grid[best], tuple(grid), tuple(errors), spreads[best], rule)


def prior_grid(train: Normal, scale: np.ndarray) -> tuple[float, ...]:
    """`GRID_SIZE` values of λ on a log scale from `WEAKEST_PRIOR` to the data's mean
    information per parameter (the mean diagonal of S YᵀW²Y S: a prior as strong as
    the whole run on an average parameter), at least `STRONGEST_PRIOR_FLOOR`."""
    information = float(np.mean(np.diag(train[0]) * scale**2))
    top = max(information, STRONGEST_PRIOR_FLOOR)
    return tuple(float(v) for v in np.geomspace(WEAKEST_PRIOR, top, GRID_SIZE))
