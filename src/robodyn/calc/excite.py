"""`robodyn excite`'s body: user values → an optimised excitation trajectory, its file and
its summary (see `identification.excitation` for the family and the criterion)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from robodyn import __version__
from robodyn.calc.clearance import MAX_SPHERES, Clearance
from robodyn.dynamics.batch import inverse_dynamics_batch
from robodyn.errors import InputError
from robodyn.identification.excitation import (
    RANDOM_SETS,
    SHRINK,
    Bounds,
    Excitation,
    Fourier,
    amplitude_scale,
    clear,
    evaluations_per_iteration,
    optimise,
    scaled,
)
from robodyn.results import Result, column
from robodyn.runs.run_file import check_run_names, check_run_path, write_run
from robodyn.values import units
from robodyn.values.coerce import Value, as_scalar
from robodyn.values.vectors import JOINT_QUANTITY_KINDS, parse_items

if TYPE_CHECKING:
    from robodyn.calc.robot_like import RobotLike

SAMPLES_PER_PERIOD = 20  # optimisation samples per period of the highest harmonic
MAX_ROWS = 10_000_000  # rows of the written trajectory
MAX_HARMONICS = 50  # K: the basis has 2K − 1 columns per joint
MAX_CELLS = 20_000_000  # rows × (3 joints + 3 (2K − 1) basis columns): ~160 MB per copy
MIN_LIMIT = 1e-6  # [rad|m, /s, /s²] a position range, velocity or acceleration limit
#                   below it moves nothing (its share of the limit would be 0/0)
MAX_SEED = 2**32 - 1
MAX_ITERATIONS = 60  # SLSQP's
MAX_SECONDS = 120.0  # [s] the default --max-seconds: the search's estimate refused beyond
LIMIT_TOLERANCE = 1e-9  # a written row may use 1 + this share of a limit (rounding)
# The cost model, an upper bound per objective evaluation (measured on a 2-core machine
# under one BLAS thread): Pinocchio's regressor per sample and joint, then an SVD of the
# stacked (samples·n) × (≤ 13 n) regressor; SLSQP's subproblem per constraint × variable².
# It bounds the random starts before they run; the search is then estimated from the
# evaluations the random starts took (`budget`).
SAMPLE_SECONDS = 1e-5
SVD_SECONDS = 3e-10
QP_SECONDS = 5e-9  # per iteration: 1.0–1.1e-9 for ir6, ur5, z1, 1.9e-9 ur10, 4.2e-9 panda
CRITERION = ("condition number of the column-scaled base regressor (Pinocchio's "
             "computeJointTorqueRegressor plus rotor inertia, viscous and Coulomb friction "
             "per joint; base columns by QR with column pivoting) stacked over the samples")


def excite(robot: RobotLike, *, duration: Value = 10.0, harmonics: int = 5,
           base_frequency: Value | None = None, rate: Value = 100.0, seed: int = 0,
           margin: Value = 0.1, acceleration_limit: Value | None = None,
           output: str | None = None, inputs: Sequence[str] = (),
           max_seconds: Value = MAX_SECONDS) -> Result:
    """An excitation trajectory of the robot, optimised for identification.

    Args:
        duration: T [s], a whole number of base periods; harmonics: K ≥ 2.
        base_frequency: f [Hz] (default 1/T: one period).
        rate: the written trajectory's samples per second [Hz]; seed: the random starts'.
        margin: the share of each limit kept free (0.1 or "10%"): positions within
            (1 − margin) of the half range about its middle, |q̇| ≤ (1 − margin)·limit.
        acceleration_limit: |q̈| limits [rad/s²|m/s²], one for all or one per joint.
        output: a .csv or .parquet file of t, q_, qd_, qdd_ (written atomically, never over
            one of `inputs`), or None.
        max_seconds: the longest optimisation allowed [s], estimated from the measured
            cost of one evaluation before the search starts (refused beyond).

    Returns:
        The summary: per joint the shares of its limits used; the condition number, what
        random trajectories of the family reach, the criterion, the collision check.

    Raises:
        InputError: a bad value, a robot without moving joints or with a floating base,
            a joint without position and velocity limits, no trajectory clear of
            collisions, an optimisation estimated over `max_seconds`.
    """
    seed = _seed(seed)
    family = _family(duration, harmonics, base_frequency)
    rows = _rows(family, _positive(rate, units.RATE, "--rate"), len(robot.joints))
    if output is not None:
        check_run_path(output)
        check_run_names([f"q_{name}" for name in robot.joints])
    share = _share(margin)
    bounds = _bounds(robot, share, acceleration_limit)
    effort = _effort(robot, share)
    samples = _sample_times(family)
    limit = _positive(max_seconds, units.TIME, "--max-seconds")
    _check_starts(robot, family, bounds, len(samples), limit, effort)
    # scipy's OpenBLAS is loaded before the limit, which holds only those loaded by then
    from scipy import linalg, optimize  # noqa: F401
    from threadpoolctl import threadpool_limits

    try:  # one BLAS thread: SLSQP's path (SVDs and their gradients) depends on the
        # summation order, so the same seed gives the same trajectory in the API too,
        # on its first call (scipy brings an OpenBLAS of its own beside numpy's)
        with threadpool_limits(limits=1, user_api="blas"):
            bounds, centred = _held_centre(robot, bounds, effort)
            clearance = Clearance(robot.model, bounds.start)
            checked = clearance if clearance.checked else None
            found = optimise(robot.model, family, bounds, samples, seed=seed,
                             clearance=checked, max_iterations=MAX_ITERATIONS,
                             measured=budget(robot, family, bounds, len(samples), limit,
                                             effort),
                             extra=_effort_constraint(robot, family, samples, effort),
                             starting=_starts_within(robot, clearance, limit))
    except ValueError as exc:
        raise InputError(f"{robot.source}: {exc}", "lower --margin or check "
                         "the collision shapes") from None
    t = np.linspace(0.0, family.duration, rows)
    x, contact = _fitted(found, bounds, t, checked)
    x, held = _within_effort(robot, family, x, t, effort, bounds.start)
    if checked is not None and contact is None:
        kept = clear(x, family, t, checked)  # shrinking for effort keeps it clear
        x, contact = (kept, None) if kept is not None else (
            x, checked.first_contact(t, family.states(x, t)[0]))
    if held:  # a joint held still excites none of its own rotor and friction columns
        excited = _without_own_columns(robot, found.columns, held)
        found = replace(found, columns=excited, base_columns=len(excited))
    if not np.array_equal(x, found.coefficients) or held:  # the written one's κ
        found = found.refitted(robot.model, x)
    q, qd, qdd = family.states(x, t)
    _check_limits(robot, bounds, q, qd, qdd)
    tau = _torques(robot, q, qd, qdd)
    _check_effort(robot, effort, tau)
    if output is not None:
        columns = {"t": t}
        for j, name in enumerate(robot.joints):
            columns |= {f"q_{name}": q[:, j], f"qd_{name}": qd[:, j], f"qdd_{name}": qdd[:, j]}
        write_run(output, columns, [robot.model.description.path, *inputs])
    result = _summary(robot, found, bounds, (t, q, qd, qdd), clearance, contact, output,
                      seed, effort_used=np.where(np.isfinite(effort),
                                                 np.abs(tau).max(axis=0) / effort, np.nan))
    if centred is not None:
        result.notes.append(centred)
    for name in held:
        j = robot.joints.index(name)
        result.warnings.append(
            f"joint '{name}' is held still at {x[j, 0]:.6g}: moving it needs more than its "
            f"effort limit with the margin ({effort[j]:.4g}; its Coulomb friction is "
            f"{_coulomb(robot)[j]:.4g}; the condition number leaves out its "
            "rotor inertia and friction); identify refuses a run in which a "
            "joint whose torque it fits does not move: leave that joint's torque out of "
            "the recorded run (it is then held, as joints a run lacks are)")
    return result


def refusal(robot: RobotLike, duration: float = 60.0) -> str | None:
    """Why `excite ROBOT --duration DURATION` (other options at their defaults) refuses
    the robot before optimising (a floating base, a joint without limits, too many
    joints), or None: for other commands' hints, without running the optimiser."""
    family = _family(duration, 5, None)
    try:
        _check_starts(robot, family, _bounds(robot, 0.1, None), len(_sample_times(family)),
                      MAX_SECONDS)
    except InputError as error:
        return error.message
    return None


def _sample_times(family: Fourier) -> np.ndarray:
    """The optimisation's sample times [s]: `SAMPLES_PER_PERIOD` per period of the
    highest harmonic, at least 50."""
    count = max(int(np.ceil(SAMPLES_PER_PERIOD * family.harmonics * family.base_frequency
                            * family.duration)), 50)
    return np.arange(count) * family.duration / count


def _seed(seed: int) -> int:
    """The random starts' seed, a whole number in [0, 2³² − 1]."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) \
            or not 0 <= seed <= MAX_SEED:
        raise InputError(f"--seed: {seed!r} is not a whole number in [0, {MAX_SEED}]")
    return int(seed)


def _rows(family: Fourier, rate: float, joints: int) -> int:
    """The written trajectory's rows at `rate` [Hz]: at least two per period of the
    highest harmonic (so it shows the motion), within `MAX_ROWS` and `MAX_CELLS`."""
    rows = round(family.duration * rate) + 1
    least = 2 * family.harmonics * family.base_frequency
    if rate < least:
        raise InputError(f"--rate: {rate:g} Hz writes fewer than 2 rows per period of the "
                         f"highest harmonic ({family.harmonics} × {family.base_frequency:g} Hz)",
                         f"give --rate {least:g} Hz or more")
    if rows > MAX_ROWS:
        raise InputError(f"--rate: {rows} rows at {rate:g} Hz over {family.duration:g} s; "
                         f"at most {MAX_ROWS}")
    cells = rows * (3 * joints + 3 * family.size)
    if cells > MAX_CELLS:
        raise InputError(f"--duration, --rate: {rows} rows of {joints} joints and "
                         f"{family.harmonics} harmonics are {cells} values in memory; "
                         f"at most {MAX_CELLS}",
                         f"lower --duration or --rate to at most "
                         f"{MAX_CELLS // (3 * joints + 3 * family.size)} rows")
    return rows


def estimated_seconds(joints: int, harmonics: int, samples: int, constraints: int,
                      iterations: int = MAX_ITERATIONS, evaluation: float | None = None
                      ) -> float:
    """The search's worst case [s]: per iteration the objective and its gradient, the
    regressor at 5n + 2 states per sample (`evaluations_per_iteration`), each
    `evaluation` [s] (None: the cost model's upper bound on a 2-core machine), and
    SLSQP's subproblem over the n (2K − 1) coefficients."""
    variables = joints * (2 * harmonics - 1)
    if evaluation is None:
        evaluation = evaluation_bound(joints, samples)
    return iterations * (evaluations_per_iteration(joints) * evaluation
                         + QP_SECONDS * constraints * variables ** 2)


def evaluation_bound(joints: int, samples: int) -> float:
    """The cost model's upper bound on one objective evaluation [s]: the regressor of
    every sample, an SVD of the (samples·n) × 13n stack."""
    return (SAMPLE_SECONDS * samples * joints
            + SVD_SECONDS * samples * joints * (13 * joints) ** 2)


def _constraints(bounds: Bounds, samples: int, effort: np.ndarray | None = None) -> int:
    """SLSQP's inequalities: two per finite limit (positions, velocities, accelerations
    and, given, efforts) and sample."""
    limited = (np.isfinite(bounds.upper).sum() + np.isfinite(bounds.velocity).sum()
               + np.isfinite(bounds.acceleration).sum()
               + (0 if effort is None else np.isfinite(effort).sum()))
    return int(2 * limited * samples)


def _check_starts(robot: RobotLike, family: Fourier, bounds: Bounds, samples: int,
                  limit: float, effort: np.ndarray | None = None) -> None:
    """Refuse, before anything runs, random starts (and the search's one iteration)
    whose cost model's upper bound is over `limit` [s]."""
    n = len(robot.joints)
    seconds = ((RANDOM_SETS + 3) * evaluation_bound(n, samples)
               + estimated_seconds(n, family.harmonics, samples,
                                   _constraints(bounds, samples, effort), iterations=1))
    if seconds > limit:
        raise InputError(
            f"{robot.source}: excite's random starts and first iteration "
            f"would take up to ~{seconds:.0f} s ({n} joints × {family.harmonics} harmonics "
            f"= {n * family.size} coefficients, {samples} samples: a {samples * n} × "
            f"{13 * n} regressor per evaluation, {evaluations_per_iteration(n)} evaluations "
            f"per iteration); at most {limit:g} s (--max-seconds)",
            _way_out(seconds))


def budget(robot: RobotLike, family: Fourier, bounds: Bounds, samples: int, limit: float,
           effort: np.ndarray | None = None) -> Callable[[float, float], None]:
    """What `optimise` calls with the measured seconds of one evaluation and of the
    collision check per iteration: refuses the search when its estimate
    (`MAX_ITERATIONS` iterations at those costs) is over `limit`."""
    n = len(robot.joints)

    def check(evaluation: float, clearance: float = 0.0) -> None:
        seconds = MAX_ITERATIONS * clearance + estimated_seconds(
            n, family.harmonics, samples, _constraints(bounds, samples, effort),
            evaluation=evaluation)
        if seconds > limit:
            checked = (f", the collision check {clearance * 1e3:.3g} ms per iteration"
                       if clearance else "")
            raise InputError(
                f"{robot.source}: excite's optimiser would take up to "
                f"~{seconds:.0f} s ({n} joints × {family.harmonics} harmonics = "
                f"{n * family.size} coefficients, {samples} samples: a {samples * n} × "
                f"{13 * n} regressor, {evaluation * 1e3:.3g} ms per evaluation as measured, "
                f"{evaluations_per_iteration(n)} evaluations per iteration{checked}, up to "
                f"{MAX_ITERATIONS} iterations); at most {limit:g} s (--max-seconds)",
                _way_out(seconds))
    return check


def _starts_within(robot: RobotLike, clearance: Clearance, limit: float
                   ) -> Callable[[int, float], None]:
    """What `optimise` calls after each random start: refuses the search when the starts
    made so far, at their pace, put all `RANDOM_SETS` over `limit` [s] (each is shrunk
    until the collision check finds it clear, which on many covering spheres costs the
    most)."""

    def check(done: int, seconds: float) -> None:
        projected = seconds * RANDOM_SETS / done
        if projected > limit:
            raise InputError(
                f"{robot.source}: excite's {RANDOM_SETS} random starts would take ~"
                f"{projected:.0f} s ({done} took {seconds:.3g} s, each "
                + (f"shrunk until the collision check of {len(clearance.pairs)} link pairs "
                   f"and {len(clearance.grounded)} links with {clearance.spheres} covering "
                   "spheres finds it clear" if clearance.checked else
                   "scaled into the limits on the samples")
                + f"); at most {limit:g} s (--max-seconds)",
                _way_out(projected))
    return check


def _way_out(seconds: float) -> str:
    """The hint of a refused optimisation: allow it, or make it smaller."""
    return (f"give --max-seconds {math.ceil(seconds)} to allow it, or lower --harmonics "
            "(2 at least) or --duration × --base-frequency (the samples are 20 per period "
            "of the highest harmonic)")


def _check_limits(robot: RobotLike, bounds: Bounds, q: np.ndarray, qd: np.ndarray,
                  qdd: np.ndarray) -> None:
    """Refuse a trajectory whose written rows leave a limit (with the margin): whatever
    the optimiser said, what is written keeps every one."""
    used = bounds.used(q, qd, qdd)
    over = np.argwhere(used > 1 + LIMIT_TOLERANCE)
    if len(over):
        kind, j = over[0]
        what = ("position range", "velocity limit", "acceleration limit")[kind]
        raise InputError(
            f"{robot.source}: excite's trajectory uses {used[kind, j]:.6g} "
            f"of the {what} of joint '{robot.joints[j]}' (with the margin); not written",
            "lower --harmonics or --margin, or give another --seed")


def _family(duration: Value, harmonics: int, base_frequency: Value | None) -> Fourier:
    """The series' shape, checked: T > 0, K ≥ 2, T a whole number of periods 1/f."""
    span = _positive(duration, units.TIME, "--duration")
    if isinstance(harmonics, bool) or not isinstance(harmonics, (int, float, np.number)) \
            or not float(harmonics).is_integer():
        raise InputError(f"--harmonics: {harmonics!r} is not a whole number",
                         f"give 2 … {MAX_HARMONICS} (5 is the default)")
    if harmonics < 2:
        raise InputError(f"--harmonics: {harmonics} is below 2", "the first harmonic is "
                         "fixed by starting and ending at rest: give 2 or more")
    if harmonics > MAX_HARMONICS:
        raise InputError(f"--harmonics: {harmonics} is above {MAX_HARMONICS}",
                         f"give 2 … {MAX_HARMONICS} (5 is the default)")
    frequency = (1 / span if base_frequency is None
                 else _positive(base_frequency, units.RATE, "--base-frequency"))
    periods = span * frequency
    if abs(periods - round(periods)) > 1e-9 * max(1.0, periods) or round(periods) < 1:
        raise InputError(f"--duration {span:g} s is {periods:g} periods of --base-frequency "
                         f"{frequency:g} Hz; it must be a whole number of them",
                         f"give --duration {max(1, round(periods)) / frequency:g} s")
    return Fourier(int(harmonics), frequency, span)


def _positive(value: Value, kind: units.Kind, what: str) -> float:
    number = as_scalar(value, kind, what)  # type: ignore[arg-type]
    if not np.isfinite(number) or number <= 0:
        raise InputError(f"{what}: {number:g} {kind.si} must be positive")
    return number


def _share(margin: Value) -> float:
    """A margin as a fraction in [0, 1): 0.1, "0.1" or "10%"."""
    text = str(margin).strip()
    try:
        share = float(text[:-1]) / 100 if text.endswith("%") else float(text)
    except ValueError:
        raise InputError(f"--margin: '{text}' is not a share (e.g. 10% or 0.1)") from None
    if not 0 <= share < 1:
        raise InputError(f"--margin: {text} is outside [0, 100 %)")
    return share


def _bounds(robot: RobotLike, share: float, acceleration: Value | None) -> Bounds:
    """The limits with the margin: positions, velocities, given accelerations."""
    model = robot.model
    where = model.description.path
    if model.floating:
        raise InputError(f"{where}: excite moves the joints of a fixed-base robot",
                         "load it with its base fixed (the default)")
    if not model.joints:
        raise InputError(f"{where}: the robot has no moving joint to excite")
    lower = np.array([np.nan if j.lower is None else j.lower for j in model.joints])
    upper = np.array([np.nan if j.upper is None else j.upper for j in model.joints])
    lower, upper = np.where(upper > lower, lower, np.nan), np.where(upper > lower, upper, np.nan)
    velocity = np.array([np.inf if not j.velocity else j.velocity for j in model.joints])
    for j, joint in enumerate(model.joints):
        if upper[j] - lower[j] < MIN_LIMIT:
            raise InputError(f"{where}: joint '{joint.name}' has position range "
                             f"[{lower[j]:g}, {upper[j]:g}], narrower than the {MIN_LIMIT:g} "
                             "excite can move in", "widen its <limit lower upper>")
        if velocity[j] < MIN_LIMIT:
            raise InputError(f"{where}: joint '{joint.name}' has velocity limit "
                             f"{velocity[j]:g}, below the {MIN_LIMIT:g} excite can move at",
                             "give it a usable <limit velocity> (0 or none: no limit)")
    middle, half = (lower + upper) / 2, (upper - lower) / 2
    keep = 1 - share
    lower, upper, velocity = _followed(robot, middle - keep * half, middle + keep * half,
                                       keep * velocity, keep)
    for j, joint in enumerate(model.joints):
        if not np.isfinite(upper[j]) and not np.isfinite(velocity[j]):
            raise InputError(f"{where}: joint '{joint.name}' has neither position nor "
                             "velocity limits, so nothing bounds its motion",
                             "give it <limit lower upper velocity> in the URDF")
    limit = np.full(len(model.joints), np.inf)
    if acceleration is not None:
        limit = _per_joint(robot, acceleration)
        if not (limit > 0).all():
            raise InputError("--acceleration-limit: every limit must be positive")
        if (limit < MIN_LIMIT).any():
            raise InputError(f"--acceleration-limit: {limit.min():g} is below the "
                             f"{MIN_LIMIT:g} excite can move at")
    return Bounds(lower, upper, velocity, keep * limit)


def _followed(robot: RobotLike, lower: np.ndarray, upper: np.ndarray,
              velocity: np.ndarray, keep: float
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The drivers' bounds with the margin, positions [rad|m] and |q̇| [/s], narrowed
    so that each mimic joint (q = multiplier·q_driver + offset) keeps its own limits
    with the margin (`keep` of its half range about its middle, of its |q̇| limit)."""
    model = robot.model
    lower, upper, velocity = lower.copy(), upper.copy(), velocity.copy()
    for mimic in model.mimics:
        d, m = mimic.driver, mimic.multiplier
        if d is None or m == 0:
            continue
        if mimic.velocity:
            velocity[d] = min(velocity[d], keep * mimic.velocity / abs(m))
        if mimic.lower is None or mimic.upper is None or not mimic.upper > mimic.lower:
            continue
        middle, half = (mimic.lower + mimic.upper) / 2, keep * (mimic.upper - mimic.lower) / 2
        low, high = sorted(((middle - half - mimic.offset) / m,
                            (middle + half - mimic.offset) / m))
        lower[d] = low if np.isnan(lower[d]) else max(lower[d], low)
        upper[d] = high if np.isnan(upper[d]) else min(upper[d], high)
        if not upper[d] - lower[d] >= MIN_LIMIT:
            driver = model.joints[d].name
            raise InputError(
                f"{model.description.path}: joint '{driver}' has no range of width "
                f"{MIN_LIMIT:g} within its limits where its mimic joint '{mimic.name}' "
                f"(q = {m:g}·q_{driver} + {mimic.offset:g}) keeps its own "
                f"[{mimic.lower:g}, {mimic.upper:g}] (with the margin)",
                "lower --margin, or widen the limits of one of the two")
    return lower, upper, velocity


def _per_joint(robot: RobotLike, value: Value) -> np.ndarray:
    """Acceleration limits [rad/s²|m/s²]: one value for every joint (each in its own
    dimension: "3 rad/s^2" is no limit for a prismatic joint), one per joint, or
    `name=value` for some joints (the others unlimited)."""
    what = "--acceleration-limit"
    if not isinstance(value, str):
        try:
            return np.full(len(robot.joints), as_scalar(
                value, units.ANGULAR_ACCELERATION, what))  # type: ignore[arg-type]
        except (InputError, TypeError, ValueError):
            return robot.values(value, "qdd", what)
    items = parse_items(value, what)
    kinds = JOINT_QUANTITY_KINDS["qdd"]
    if len(items) == 1 and items[0].name is None:
        return np.array([items[0].to_si(kinds[int(prismatic)], f"{what} of joint '{name}'")
                         for name, prismatic in zip(robot.joints, robot.model.prismatic,
                                                    strict=True)])
    limit = robot.values(value, "qdd", what)
    named = {item.name for item in items if item.name is not None}
    if named:  # a joint not named has no limit (a vector's others-0 would be a limit of 0)
        limit = np.where([name in named for name in robot.joints], limit, np.inf)
    return limit


def _without_own_columns(robot: RobotLike, columns: np.ndarray, held: list[str]
                         ) -> np.ndarray:
    """The base columns without the rotor inertia, viscous and Coulomb columns of the
    joints held still (`identification.excitation.Regressor.stacked`'s layout: after
    the bodies' 10 each, n of each kind)."""
    n = len(robot.joints)
    inertial = 10 * (robot.model.model.njoints - 1)
    own = [inertial + k * n + robot.joints.index(name) for name in held for k in range(3)]
    return np.setdiff1d(columns, own)


def _effort(robot: RobotLike, share: float) -> np.ndarray:
    """Each joint's largest |τ| [N·m|N]: its URDF effort limit less the margin (inf
    where the URDF gives none, or 0, which URDFs write for "unlimited")."""
    return np.array([(1 - share) * j.effort if j.effort else np.inf
                     for j in robot.model.joints])


def _torques(robot: RobotLike, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
             ) -> np.ndarray:
    """τ (M, n) of the rows: Pinocchio's RNEA (rotor inertia included) with the URDF's
    friction, as `inverse --trajectory` computes it."""
    return inverse_dynamics_batch(robot.model, q, qd, qdd, threads=1)


def _effort_constraint(robot: RobotLike, family: Fourier, t: np.ndarray,
                       effort: np.ndarray) -> list[dict[str, object]]:
    """The effort limits as SLSQP's nonlinear inequalities (none without a limit): per
    limited joint and sample, limit − τ ≥ 0 and limit + τ ≥ 0 (smooth, as the kinematic
    limits are per sample), with their gradients: Pinocchio's RNEA derivatives at each
    sample, reduced to the user's joints, plus the viscous friction's (Coulomb's is 0
    off q̇ = 0), through the Fourier basis."""
    model = robot.model
    coulomb = _coulomb(robot)
    # a joint whose Coulomb friction alone takes its limit cannot move within it: no
    # constraint could hold (SLSQP would only fail on it); `_within_effort` holds it still
    limited = np.flatnonzero(np.isfinite(effort) & (coulomb < effort))
    if not len(limited):
        return []
    n, size = len(robot.joints), family.size
    P, V, A = family.basis(t)
    data = model.model.createData()
    viscous = model.reduce_matrix(np.diag(model.joint_friction()[0]))
    bound = np.tile(effort[limited], len(t))

    def values(flat: np.ndarray) -> np.ndarray:
        tau = _torques(robot, *family.states(flat.reshape(n, size), t))[:, limited].ravel()
        return np.concatenate([bound - tau, bound + tau])

    def jacobian(flat: np.ndarray) -> np.ndarray:
        q, qd, qdd = family.states(flat.reshape(n, size), t)
        configurations = model.configurations(q)
        v, a = model.expand(qd), model.expand(qdd)
        rows = np.empty((len(t), len(limited), n, size))
        for k in range(len(t)):
            dq, dv, da = (model.reduce_matrix(np.asarray(d))[limited] for d in
                          pin.computeRNEADerivatives(model.model, data, configurations[:, k],
                                                     v[k], a[k]))
            rows[k] = (dq[:, :, None] * P[k] + (dv + viscous[limited])[:, :, None] * V[k]
                       + da[:, :, None] * A[k])
        gradient = rows.reshape(len(t) * len(limited), n * size)
        return np.vstack([-gradient, gradient])

    return [{"type": "ineq", "fun": values, "jac": jacobian}]


def _coulomb(robot: RobotLike) -> np.ndarray:
    """Each user joint's Coulomb friction [N·m|N] as `_torques` applies it (the URDF's,
    or a rotor file's)."""
    return np.abs(robot.model.reduce(robot.model.joint_friction()[1]))


def _holding(robot: RobotLike, q: np.ndarray) -> np.ndarray:
    """|τ| (n,) of holding the pose q still: the gravity torques."""
    still = np.zeros((1, len(robot.joints)))
    return np.abs(_torques(robot, q[None, :], still, still))[0]


HOLDING_SHARES = (0.5, 0.75, 1.0)  # of the effort limit a centre may take to hold, tried


def _held_centre(robot: RobotLike, bounds: Bounds, effort: np.ndarray
                 ) -> tuple[Bounds, str | None]:
    """The bounds with the motion's centre at a pose every joint holds within its effort
    limit less the margin: the middle of the ranges where it holds, else the pose
    nearest the middle (in half ranges) that holds with half the limit to spare (then a
    quarter, then none) to move with: scipy's SLSQP on Pinocchio's gravity torques and
    their derivatives. A note says where and why.

    Raises:
        InputError: no pose found holds (the joint and its torque named).
    """
    middle = bounds.middle
    tau = _holding(robot, middle)
    if not (tau > effort).any():
        return bounds, None
    from scipy.optimize import minimize

    limited = np.flatnonzero(np.isfinite(effort))
    model = robot.model
    data = model.model.createData()
    lower = np.where(np.isfinite(bounds.lower), bounds.lower, middle - np.pi)
    upper = np.where(np.isfinite(bounds.upper), bounds.upper, middle + np.pi)
    half = (upper - lower) / 2

    def shares(q: np.ndarray) -> np.ndarray:  # g_j(q) / limit_j of the limited joints
        gravity = model.reduce(np.asarray(pin.computeGeneralizedGravity(
            model.model, data, model.configurations(q[None, :])[:, 0])))
        return gravity[limited] / effort[limited]

    def slopes(q: np.ndarray) -> np.ndarray:  # d shares / dq
        derivative = np.asarray(pin.computeGeneralizedGravityDerivatives(
            model.model, data, model.configurations(q[None, :])[:, 0]))
        return model.reduce_matrix(derivative)[limited] / effort[limited, None]

    centre, held = middle, tau
    for share in HOLDING_SHARES:
        answer = minimize(
            lambda q: float(np.sum(((q - middle) / half) ** 2)), centre,
            jac=lambda q: 2 * (q - middle) / half**2, method="SLSQP",
            bounds=list(zip(lower, upper, strict=True)),
            constraints=[{"type": "ineq", "fun": lambda q, s=share: s - shares(q),
                          "jac": lambda q: -slopes(q)},
                         {"type": "ineq", "fun": lambda q, s=share: s + shares(q),
                          "jac": slopes}],
            options={"maxiter": 200, "ftol": 1e-12})
        centre = np.clip(answer.x, lower, upper)
        held = _holding(robot, centre)
        if not (held > effort * (1 - 1e-9)).any():
            break
    worst = int(np.argmax(tau - effort))
    unit = "N" if model.prismatic[worst] else "N·m"
    if (held > effort * (1 - 1e-9)).any():
        j = int(np.argmax(held / effort))
        raise InputError(
            f"{robot.source}: joint '{robot.joints[j]}' cannot hold its weight within its "
            f"effort limit with the margin ({effort[j]:.4g} {unit}) at any pose found "
            f"within the position limits (at least {held[j]:.4g} {unit}; at the middle of "
            f"the ranges joint '{robot.joints[worst]}' needs {tau[worst]:.4g})",
            "lower --margin, or check the joint's <limit effort> and its links' masses")
    shown = " ".join(f"{v:.4g}" for v in centre)
    note = (f"the motion is centred at q = {shown}, the pose nearest the middle of the "
            f"ranges where every joint holds its weight within its effort limit, not at "
            f"the middle, where joint '{robot.joints[worst]}' needs |τ| = "
            f"{tau[worst]:.4g} {unit} to hold, above its effort limit with the margin "
            f"({effort[worst]:.4g} {unit})")
    return replace(bounds, centre=centre), note


EFFORT_GRID = 20_000  # times where the effort is checked while shrinking, at most
OWN_SHRINKS = 10  # shrinks of a joint's own motion before it is held still instead
CREEP = 1e-6  # a joint's motion shrunk this far: still over only by its friction
WRITTEN_STEPS = 10  # shrinks judged on the written rows, once the grid's pass


def _within_effort(robot: RobotLike, family: Fourier, x: np.ndarray, t: np.ndarray,
                   effort: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """x with its motion about q0 shrunk until the torques of inverse dynamics keep every
    effort limit on the written rows, and the joints held still for it.

    A joint over its limit has its own motion shrunk by `SHRINK`; after `OWN_SHRINKS`
    shrinks it is held still at q0 if standing still brings it within its limit while
    its motion shrunk to `CREEP` of itself does not (its friction leaves no effort to
    move it: at rest its Coulomb friction is 0); while joints are over with their own
    motion gone, or are over for another reason (the others' motion or gravity loads
    them), every joint's motion shrinks and q0 moves toward `centre` by the same factor.
    The centre holds (`_held_centre`), so this ends within them."""
    held: list[str] = []
    if not np.isfinite(effort).any():
        return x, held
    grid = t if len(t) <= EFFORT_GRID else np.linspace(t[0], t[-1], EFFORT_GRID)
    shrinks = np.zeros(len(effort), dtype=int)
    on_rows = 0  # steps judged on more rows than the grid (up to MAX_ROWS): a few at most
    for _ in range(400):
        over = np.abs(_torques(robot, *family.states(x, grid))).max(axis=0) > effort
        on_rows += len(grid) > EFFORT_GRID
        if not over.any():
            if grid is t:
                break
            grid = t  # the written rows too
            continue
        if on_rows > WRITTEN_STEPS:
            break  # `_check_effort` refuses what is still over
        moving = over & (np.abs(x[:, 1:]).max(axis=1) > 0)
        hold = moving & (shrinks >= OWN_SHRINKS)
        if not moving.any() or (hold & ~_freed_by_holding(robot, family, x, grid, effort,
                                                          hold)).any():
            # the others' motion, q0 or gravity load them: everything shrinks
            x = scaled(x, SHRINK)
            x[:, 0] = centre + SHRINK * (x[:, 0] - centre)
            continue
        x = scaled(x, np.where(hold, 0.0, np.where(moving, SHRINK, 1.0)))
        shrinks += moving
        held += [robot.joints[j] for j in np.flatnonzero(hold)]
    return x, held


def _freed_by_holding(robot: RobotLike, family: Fourier, x: np.ndarray, grid: np.ndarray,
                      effort: np.ndarray, hold: np.ndarray) -> np.ndarray:
    """Per joint: within its effort limit standing still, and over with its motion shrunk
    to `CREEP` of itself (the joints of `hold` only; the others as they move): its Coulomb
    friction takes its effort, so only holding it frees it."""
    if not hold.any():
        return np.ones(len(hold), dtype=bool)
    within, creeping = (
        np.abs(_torques(robot, *family.states(scaled(x, np.where(hold, share, 1.0)),
                                              grid))).max(axis=0) <= effort
        for share in (0.0, CREEP))
    return within & ~creeping


def _check_effort(robot: RobotLike, effort: np.ndarray, tau: np.ndarray) -> None:
    """Refuse written rows whose torques leave an effort limit (with the margin)."""
    used = np.abs(tau).max(axis=0) / effort
    over = np.flatnonzero(used > 1 + LIMIT_TOLERANCE)
    if len(over):
        j = int(over[0])
        raise InputError(
            f"{robot.source}: excite's trajectory uses {used[j]:.6g} of the effort limit "
            f"of joint '{robot.joints[j]}' (with the margin); not written",
            "lower --harmonics or --margin, or give another --seed")


def _fitted(found: Excitation, bounds: Bounds, t: np.ndarray, clearance: Clearance | None
            ) -> tuple[np.ndarray, str | None]:
    """The coefficients scaled into the limits on the written samples too, and shrunk
    until clear there; the contact left, if any."""

    x = scaled(found.coefficients,
               np.minimum(1.0, amplitude_scale(found.family, found.coefficients, bounds, t)))
    if clearance is None:
        return x, None
    kept = clear(x, found.family, t, clearance)
    if kept is None:
        return x, clearance.first_contact(t, found.family.states(x, t)[0])
    return kept, None


def _summary(robot: RobotLike, found: Excitation, bounds: Bounds,
             run: tuple[np.ndarray, ...], clearance: Clearance, contact: str | None,
             output: str | None, seed: int, effort_used: np.ndarray) -> Result:
    """The per-joint shares of the limits, the conditioning and the checks, as a Result."""
    t, q, qd, qdd = run
    n = len(robot.joints)
    used = bounds.used(q, qd, qdd)
    keep = found.family
    columns = [column("q_min", "q min", q.min(axis=0), _kinds(robot, "q")),
               column("q_max", "q max", q.max(axis=0), _kinds(robot, "q")),
               column("position_used", "range used", used[0], [units.NUMBER] * n),
               column("velocity_used", "q̇ limit used", used[1], [units.NUMBER] * n),
               column("acceleration_used", "q̈ limit used", used[2], [units.NUMBER] * n),
               column("effort_used", "effort used", effort_used, [units.NUMBER] * n)]
    result = Result("excite", robot.name, robot.joints, columns)
    random = np.array(found.random_conditions)
    result.info = {
        "condition_number": found.condition,
        "random_median": float(np.median(random)), "random_best": float(random.min()),
        "random_sets": len(random), "base_columns": found.base_columns,
        "regressor_columns": found.total_columns, "samples": len(found.samples),
        "rows": len(t), "duration": keep.duration, "harmonics": keep.harmonics,
        "base_frequency": keep.base_frequency, "seed": seed,
        "optimiser": f"scipy SLSQP, {found.iterations} iterations: {found.message}",
        "criterion": CRITERION,
        "collisions": _collision_words(clearance, contact)}
    if output is not None:
        result.info["trajectory"] = output
    result.inputs = {"robot": robot.source, "versions": {"robodyn": __version__}}
    result.notes.append("used: the share of each limit with the margin taken off the "
                        "URDF's (position about the middle of its range; effort: the "
                        "largest |τ| of inverse dynamics with the URDF's friction over "
                        "the written rows)")
    if robot.model.mimics:
        result.notes.append("a joint's limits include its mimic joints' (with the margin), "
                            "mapped through their coupling, where those are tighter")
    if contact is not None:
        result.warnings.append(f"the trajectory touches: {contact}")
    if not found.converged:
        result.warnings.append(
            f"scipy's SLSQP ended without success after {found.iterations} iterations: "
            f"{found.message}; the trajectory is "
            + ("the best random start" if found.from_start else "the best point it reached")
            + f" (condition number {found.condition:.6g}; random median "
            f"{float(np.median(random)):.6g}) and keeps every limit with the margin on "
            "every written row (checked); another --seed or --harmonics may do better")
    return result


def _collision_words(clearance: Clearance, contact: str | None) -> str:
    """What the collision check covered, in words."""
    if clearance.too_many is not None:
        return (f"not checked: the collision primitives take {clearance.too_many} covering "
                f"spheres, more than {MAX_SPHERES}")
    if not clearance.bodies:
        return "not checked: the URDF has no primitive collision geometry"
    words = (f"{len(clearance.pairs)} link pairs and {len(clearance.grounded)} links "
             "against the ground (z = 0) checked with covering spheres: "
             + ("clear" if contact is None else f"touching ({contact})"))
    if clearance.skipped_meshes:
        words += f"; collision meshes not checked ({', '.join(clearance.skipped_meshes)})"
    return words


def _kinds(robot: RobotLike, quantity: str) -> list[units.Kind]:

    return [JOINT_QUANTITY_KINDS[quantity][int(p)] for p in robot.model.prismatic]
