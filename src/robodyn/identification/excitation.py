"""Excitation trajectories: a finite Fourier series per joint, optimised for identification.

The family (Swevers et al. 1997), per joint j, with ω_f = 2π f the base frequency:

    q_j(t) = q0_j + Σ_k a_jk/(ω_f k) sin(ω_f k t) − b_jk/(ω_f k) cos(ω_f k t),  k = 1 … K

It starts and ends at rest: the duration is a whole number of base periods (so the
series is periodic over it), and the first harmonic is eliminated by the two linear
conditions q̇(0) = Σ_k a_jk = 0 and q̈(0) = ω_f Σ_k k b_jk = 0 (a_j1 = −Σ_{k≥2} a_jk,
b_j1 = −Σ_{k≥2} k b_jk). The free coefficients of a joint are x_j = [q0_j, a_j2 … a_jK,
b_j2 … b_jK]; q, q̇ and q̈ are linear in them, so every limit is a linear constraint on
the samples.

The criterion: the condition number of the column-scaled base regressor stacked over
the samples (each column divided by its norm, so units do not weigh). The regressor is
Pinocchio's `computeJointTorqueRegressor` (10 inertial parameters per body) with, per
joint, the columns of a rotor inertia (q̈), viscous (q̇) and Coulomb (sign q̇) friction;
the base columns are chosen once by a QR decomposition with column pivoting of the
regressor stacked over random states. scipy's SLSQP minimises log κ from the best of
the seeded random starts, with the limits as linear constraints on the samples and an
optional clearance (self-collision, ground) as a nonlinear one. Its gradient is the
singular values' (`Regressor.log_condition_gradient`): the regressor at 5n + 1 states per
sample, where finite differences in the n (2K − 1) coefficients took an SVD and the
regressor of every sample per coefficient (solo12 at the defaults: 16 → 6 s).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Protocol

import numpy as np
import pinocchio as pin

from robodyn.identification.base import independent_columns

if TYPE_CHECKING:
    from robodyn.model.robot_model import RobotModel

RANDOM_SETS = 20  # random coefficient sets compared against (and the starts tried)
SHRINK = 0.8  # amplitude factor per step while a trajectory is not clear
STATE_STEP = 1e-5  # [rad|m] the central difference of the regressor in q (~ε^⅓)


class Clearance(Protocol):
    """Positions (M, n) [rad|m] → clearances (C,) [m], each the least over the samples;
    `gradient` adds the sample of each least and its derivative by that sample's
    positions (C, n)."""

    def __call__(self, positions: np.ndarray) -> np.ndarray: ...

    def gradient(self, positions: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


@dataclass(frozen=True)
class Fourier:
    """The trajectory family.

    Attributes:
        harmonics: K ≥ 2 (the first is fixed by the rest conditions).
        base_frequency: f [Hz]; duration: T [s], a whole number of periods 1/f.
    """

    harmonics: int
    base_frequency: float
    duration: float

    @property
    def size(self) -> int:
        """Free coefficients per joint: q0, a_2 … a_K, b_2 … b_K."""
        return 2 * self.harmonics - 1

    def basis(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """P, V, A (M, size) with q_j = P x_j, q̇_j = V x_j, q̈_j = A x_j at times t [s]."""
        w = 2 * np.pi * self.base_frequency
        t = np.asarray(t, dtype=float)[:, None]
        k = np.arange(2, self.harmonics + 1)[None, :]
        s1, c1, sk, ck = np.sin(w * t), np.cos(w * t), np.sin(w * k * t), np.cos(w * k * t)
        one, zero = np.ones_like(t), np.zeros_like(t)
        position = np.hstack([one, sk / (w * k) - s1 / w, -ck / (w * k) + k * c1 / w])
        velocity = np.hstack([zero, ck - c1, sk - k * s1])
        acceleration = np.hstack([zero, -w * k * sk + w * s1, w * k * ck - k * w * c1])
        return position, velocity, acceleration

    def states(self, x: np.ndarray, t: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q̇, q̈ (M, n) [rad|m, /s, /s²] of coefficients x (n, size) at times t [s]."""
        P, V, A = self.basis(t)
        return P @ x.T, V @ x.T, A @ x.T


@dataclass(frozen=True)
class Bounds:
    """The limits a trajectory keeps (margins already applied), per joint.

    Attributes:
        lower, upper: positions [rad|m] (NaN: none).
        velocity, acceleration: the largest |q̇|, |q̈| (inf: none).
        centre: where the motion is centred (None: the middle of the ranges).
    """

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    centre: np.ndarray | None = None

    @property
    def middle(self) -> np.ndarray:
        """The middle of each position range (0 without one) [rad|m]."""
        middle = (self.lower + self.upper) / 2
        return np.where(np.isfinite(middle), middle, 0.0)

    @property
    def start(self) -> np.ndarray:
        """Where the random starts centre their motion: `centre` where one is given
        (a pose the drives can hold, `calc.excite`), else the middle of the ranges."""
        return self.middle if self.centre is None else self.centre

    def used(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """(3, n): the share of each limit a trajectory uses (position about the range's
        middle, |q̇|, |q̈|; NaN where there is no limit)."""
        half = (self.upper - self.lower) / 2
        with np.errstate(invalid="ignore", divide="ignore"):
            shares = np.vstack([np.abs(q - self.middle).max(axis=0) / half,
                                np.abs(qd).max(axis=0) / self.velocity,
                                np.abs(qdd).max(axis=0) / self.acceleration])
        limited = np.vstack([np.isfinite(half), np.isfinite(self.velocity),
                             np.isfinite(self.acceleration)])
        return np.where(limited, shares, np.nan)


class Regressor:
    """The base regressor of a model: Pinocchio's inertial columns plus each joint's
    rotor inertia, viscous and Coulomb friction columns, reduced to the base columns."""

    def __init__(self, model: RobotModel) -> None:
        self.model = model
        self.data = model.model.createData()
        self.columns: np.ndarray | None = None  # the base columns, once chosen

    def inertial(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Pinocchio's inertial regressor (M, n, 10·bodies) of states (M, n) of the user's
        joints [rad|m, /s, /s²], Gᵀ Y per sample (mimic joints follow their drivers)."""
        robot = self.model
        configurations = robot.configurations(q)
        v, a = robot.expand(qd), robot.expand(qdd)
        Y = np.empty((len(q), robot.model.nv, 10 * (robot.model.njoints - 1)))
        for i in range(len(q)):
            Y[i] = pin.computeJointTorqueRegressor(robot.model, self.data, configurations[:, i],
                                                   v[i], a[i])
        return np.swapaxes(robot.reduce(np.swapaxes(Y, 1, 2)), 1, 2)

    def stacked(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """The full regressor (M·n, 10·bodies + 3n) of states (M, n) of the user's joints
        [rad|m, /s, /s²]: the inertial columns, then per joint its rotor inertia (q̈),
        viscous (q̇) and Coulomb (sign q̇) friction columns."""
        return _with_friction(self.inertial(q, qd, qdd), qd, qdd)

    def choose_columns(self, W: np.ndarray) -> np.ndarray:
        """The base columns of a well-excited stacked regressor (sorted), by the rank
        decision of the base parameters (`base.independent_columns`)."""
        _, pivots, rank, _ = independent_columns(W)
        self.columns = np.sort(pivots[:rank])
        return self.columns

    def condition(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> float:
        """κ of the column-scaled base regressor over the states (inf when singular)."""
        assert self.columns is not None
        return condition_number(self.stacked(q, qd, qdd)[:, self.columns])

    def log_condition_gradient(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
                               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """d log κ / d(q, q̇, q̈) (each (M, n)) at the states (zeros where κ is inf).

        With W̃ = S D⁻¹ (S the base columns, D their norms) and σ = uᵀ W̃ v a simple
        singular value, dσ = Σ G ∘ dS with G = u ṽᵀ − σ W̃ diag(v ∘ ṽ), ṽ = D⁻¹ v (the
        second term is the columns' norms moving). dS by state: the inertial columns are
        quadratic in q̇ and linear in q̈ (central and forward differences of unit steps
        are exact there), central differences of `STATE_STEP` in q; the friction columns
        are q̈, q̇ (slope 1) and sign q̇ (slope 0)."""
        assert self.columns is not None
        M, n = q.shape
        zeros = np.zeros((M, n))
        base = self.inertial(q, qd, qdd)
        width = base.shape[2] + 3 * n
        S = _with_friction(base, qd, qdd)[:, self.columns]
        norms = np.linalg.norm(S, axis=0)
        if not (norms > 0).all():
            return zeros, zeros, zeros
        scaled = S / norms
        U, sigma, Vt = np.linalg.svd(scaled, full_matrices=False)
        if not sigma[-1] > 0:
            return zeros, zeros, zeros
        G = np.zeros_like(S)
        for k, sign in ((0, 1.0), (-1, -1.0)):
            v = Vt[k] / norms
            G += sign / sigma[k] * (np.outer(U[:, k], v) - sigma[k] * scaled * (Vt[k] * v))
        H = np.zeros((M * n, width))
        H[:, self.columns] = G
        H = H.reshape(M, n, width)
        inertial = base.shape[2]
        h_inertial = H[:, :, :inertial]
        gq, gv, ga = zeros.copy(), zeros.copy(), zeros.copy()
        for j in range(n):
            step = np.zeros(n)
            step[j] = STATE_STEP
            plus = self.inertial(q + step, qd, qdd)
            minus = self.inertial(q - step, qd, qdd)
            gq[:, j] = np.einsum("mrc,mrc->m", h_inertial, plus - minus) / (2 * STATE_STEP)
            step[j] = 1.0
            plus = self.inertial(q, qd + step, qdd)
            minus = self.inertial(q, qd - step, qdd)
            gv[:, j] = np.einsum("mrc,mrc->m", h_inertial, plus - minus) / 2 + H[
                :, j, inertial + n + j]
            ga[:, j] = np.einsum("mrc,mrc->m", h_inertial,
                                 self.inertial(q, qd, qdd + step) - base) + H[:, j, inertial + j]
        return gq, gv, ga


def _with_friction(inertial: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """The inertial regressor (M, n, p) stacked (M·n, p + 3n) with each joint's rotor
    inertia (q̈), viscous (q̇) and Coulomb (sign q̇) friction columns."""
    M, n = qd.shape
    eye = np.eye(n)
    W = np.concatenate([inertial, qdd[:, :, None] * eye, qd[:, :, None] * eye,
                        np.sign(qd)[:, :, None] * eye], axis=2)
    return W.reshape(M * n, -1)


def condition_number(W: np.ndarray) -> float:
    """κ = σ_max/σ_min of W with each column scaled to unit norm (inf when singular)."""
    norms = np.linalg.norm(W, axis=0)
    if not (norms > 0).all():
        return float("inf")
    sigma = np.linalg.svd(W / norms, compute_uv=False)
    return float(sigma[0] / sigma[-1]) if sigma[-1] > 0 else float("inf")


def evaluations_per_iteration(joints: int) -> int:
    """The regressor's evaluations (over every sample) an SLSQP iteration costs: the
    objective once, and its gradient (`Regressor.log_condition_gradient`) at the states
    and 5 n nearby ones."""
    return 5 * joints + 2


def amplitude_scale(family: Fourier, x: np.ndarray, bounds: Bounds, t: np.ndarray
                    ) -> np.ndarray:
    """Per joint, the largest factor s of the motion about q0 that keeps the samples at t
    inside the bounds (x's q0 must lie inside its range)."""
    q, qd, qdd = family.states(x, t)
    dq = q - x[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        limits = [np.where(np.isfinite(bounds.upper), (bounds.upper - x[:, 0]), np.inf)
                  / dq.max(axis=0),
                  np.where(np.isfinite(bounds.lower), (x[:, 0] - bounds.lower), np.inf)
                  / -dq.min(axis=0),
                  bounds.velocity / np.abs(qd).max(axis=0),
                  bounds.acceleration / np.abs(qdd).max(axis=0)]
    scale = np.min([np.where(s > 0, s, np.inf) for s in limits], axis=0)
    return np.where(np.isfinite(scale), scale, 1.0)


def scaled(x: np.ndarray, factor: np.ndarray | float) -> np.ndarray:
    """The coefficients with the motion about q0 multiplied by `factor` (per joint)."""
    out = x.copy()
    out[:, 1:] *= np.asarray(factor, dtype=float).reshape(-1, 1) if np.ndim(factor) else factor
    return out


def clear(x: np.ndarray, family: Fourier, t: np.ndarray, clearance: Clearance | None
          ) -> np.ndarray | None:
    """x, or its motion shrunk by `SHRINK` until the clearance holds (None if never)."""
    if clearance is None:
        return x
    for _ in range(40):
        if (clearance(family.states(x, t)[0]) >= 0).all():
            return x
        x = scaled(x, SHRINK)
    return None


def random_coefficients(family: Fourier, bounds: Bounds, rng: np.random.Generator,
                        t: np.ndarray, clearance: Clearance | None = None
                        ) -> np.ndarray | None:
    """A random member of the family (normal a, b about the ranges' middles) scaled
    per joint to fill its limits on the samples t [s], shrunk until clear."""
    n = len(bounds.lower)
    x = np.column_stack([bounds.start, rng.standard_normal((n, family.size - 1))])
    return clear(scaled(x, amplitude_scale(family, x, bounds, t)), family, t, clearance)


@dataclass
class Excitation:
    """An optimised excitation trajectory.

    Attributes:
        family, coefficients: the trajectory (coefficients (n, size), SI).
        condition: κ of the column-scaled base regressor on the optimisation samples.
        start_condition: κ of the start (the best random set).
        random_conditions: κ of each random set scaled into the limits.
        base_columns: how many base columns the regressor has (of `total_columns`).
        iterations, converged, message: what SLSQP said.
        samples: the optimisation samples' times [s]; columns: the base columns.
        from_start: whether the coefficients are the best random start's (SLSQP's point
            did no better).
    """

    family: Fourier
    coefficients: np.ndarray
    condition: float
    start_condition: float
    random_conditions: list[float]
    base_columns: int
    total_columns: int
    iterations: int
    converged: bool
    message: str
    samples: np.ndarray = field(repr=False)
    columns: np.ndarray = field(repr=False)
    from_start: bool = False

    def refitted(self, model: RobotModel, coefficients: np.ndarray) -> Excitation:
        """This excitation with other coefficients (its motion scaled or shrunk after the
        search) and their κ, on the same samples and base columns."""
        regressor = Regressor(model)
        regressor.columns = self.columns
        kappa = regressor.condition(*self.family.states(coefficients, self.samples))
        return replace(self, coefficients=coefficients, condition=kappa)


def optimise(model: RobotModel, family: Fourier, bounds: Bounds, samples: np.ndarray,
             seed: int = 0, clearance: Clearance | None = None, max_iterations: int = 60,
             measured: Callable[[float, float], None] | None = None,
             extra: Sequence[dict[str, object]] = (),
             starting: Callable[[int, float], None] | None = None) -> Excitation:
    """The member of the family of least regressor condition number within the bounds.

    Args:
        model: the robot; family: the series; bounds: the limits (with margins).
        samples: times [s] where limits, clearance and κ are evaluated.
        seed: the random starts' seed (the result is deterministic for it).
        clearance: positions (M, n) → clearances [m] that must stay ≥ 0, or None.
        extra: further SLSQP inequality constraints on the flat coefficients (n·size),
            e.g. the effort limits (`calc.excite`).
        measured: called before the search with the seconds one objective evaluation
            took (the mean over the random starts' κ) and the seconds the clearance costs
            per iteration (its value twice and its gradient, at the start; 0 without
            one); it may raise to stop there.
        starting: called after each random start with how many are made and the seconds
            they took (each is shrunk until clear: the clearance may cost most); it may
            raise to stop there.

    Raises:
        ValueError: no random start is clear of collisions.
    """
    from scipy.optimize import minimize

    regressor = Regressor(model)
    rng = np.random.default_rng(seed)
    starts: list[np.ndarray | None] = []
    began = time.perf_counter()
    for _ in range(RANDOM_SETS):
        starts.append(random_coefficients(family, bounds, rng, samples, clearance))
        if starting is not None:
            starting(len(starts), time.perf_counter() - began)
    usable = [x for x in starts if x is not None]
    if not usable:
        raise ValueError("no random trajectory of the family is clear of collisions")
    W = np.vstack([regressor.stacked(*family.states(x, samples)) for x in usable[:3]])
    columns = regressor.choose_columns(W)
    started = time.perf_counter()
    random = [regressor.condition(*family.states(x, samples)) for x in usable]
    evaluation = (time.perf_counter() - started) / len(usable)
    best = usable[int(np.argmin(random))]
    if measured is not None:
        measured(evaluation, _clearance_seconds(clearance, family.states(best, samples)[0]))
    shape = best.shape

    def objective(flat: np.ndarray) -> float:
        kappa = regressor.condition(*family.states(flat.reshape(shape), samples))
        return float(np.log(kappa)) if np.isfinite(kappa) else 1e3

    P, V, A = family.basis(samples)

    def gradient(flat: np.ndarray) -> np.ndarray:  # q = P xⱼ, q̇ = V xⱼ, q̈ = A xⱼ
        gq, gv, ga = regressor.log_condition_gradient(*family.states(flat.reshape(shape),
                                                                     samples))
        return (gq.T @ P + gv.T @ V + ga.T @ A).ravel()

    constraints: list[dict[str, object]] = [_linear_limits(family, bounds, samples)]
    if clearance is not None:
        constraints.append(_clearance_constraint(clearance, family, samples, shape))
    constraints += list(extra)
    answer = minimize(objective, best.ravel(), jac=gradient, method="SLSQP",
                      constraints=constraints,
                      options={"maxiter": max_iterations, "ftol": 1e-4})
    x = answer.x.reshape(shape)
    x = scaled(x, np.minimum(1.0, amplitude_scale(family, x, bounds, samples)))
    kept = clear(x, family, samples, clearance)
    kappa = np.inf if kept is None else regressor.condition(*family.states(kept, samples))
    from_start = kept is None or not kappa < min(random)
    if kept is None or from_start:
        kept, kappa = best, min(random)
    return Excitation(family, kept, float(kappa), float(min(random)), random,
                      len(columns), W.shape[1], int(answer.nit),
                      bool(answer.success), str(answer.message), samples, columns,
                      from_start)


def _clearance_seconds(clearance: Clearance | None, positions: np.ndarray) -> float:
    """The clearance's cost per SLSQP iteration [s]: its value twice (the iterate and a
    line-search step) and its gradient, timed at `positions` (0 without a clearance)."""
    if clearance is None:
        return 0.0
    started = time.perf_counter()
    clearance(positions)
    value = time.perf_counter() - started
    started = time.perf_counter()
    clearance.gradient(positions)
    return 2 * value + time.perf_counter() - started


def _clearance_constraint(clearance: Clearance, family: Fourier, t: np.ndarray,
                          shape: tuple[int, ...]) -> dict[str, object]:
    """The clearance as SLSQP's nonlinear inequality with its (sub)gradient: each value
    is a least over the samples, so it moves with the positions of the sample where it
    is reached (`gradient` of the clearance gives their derivative)."""
    P = family.basis(t)[0]
    n, p = shape

    def jacobian(flat: np.ndarray) -> np.ndarray:
        _, where, slope = clearance.gradient(family.states(flat.reshape(shape), t)[0])
        return (slope[:, :, None] * P[where][:, None, :]).reshape(len(where), n * p)

    return {"type": "ineq", "jac": jacobian,
            "fun": lambda flat: clearance(family.states(flat.reshape(shape), t)[0])}


def _linear_limits(family: Fourier, bounds: Bounds, t: np.ndarray) -> dict[str, object]:
    """The bounds on the samples as SLSQP's linear inequalities c − A x ≥ 0 (x flat)."""
    P, V, A = family.basis(t)
    n, p = len(bounds.lower), family.size
    rows, limits = [], []
    for j in range(n):
        block = []
        if np.isfinite(bounds.upper[j]):
            block += [(P, bounds.upper[j]), (-P, -bounds.lower[j])]
        if np.isfinite(bounds.velocity[j]):
            block += [(V, bounds.velocity[j]), (-V, bounds.velocity[j])]
        if np.isfinite(bounds.acceleration[j]):
            block += [(A, bounds.acceleration[j]), (-A, bounds.acceleration[j])]
        for matrix, limit in block:
            wide = np.zeros((len(t), n * p))
            wide[:, j * p:(j + 1) * p] = matrix
            rows.append(wide)
            limits.append(np.full(len(t), limit))
    G, c = np.vstack(rows), np.concatenate(limits)
    return {"type": "ineq", "fun": lambda flat: c - G @ flat, "jac": lambda flat: -G}
