"""Engineering diagnostics of the model, over configurations sampled within the limits.

Each check is one finding per robot at most: the worst sample, with its numbers. Every
measured number, the pose where its largest value occurred, and the tolerance it was
judged by are kept as evidence (`Target.evidence`) for reports, pass or fail. The
identities are judged on Pinocchio's model with every joint independent (its energy
algorithms refuse mimic joints); a robot with mimic joints also has its coupled model,
Gᵀ M G, judged (D011, `checks.coupled`); the energy drift is `checks.drift`.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from robodyn.checks.context import Target
from robodyn.checks.coupled import check_coupled
from robodyn.checks.drift import check_energy_drift
from robodyn.checks.measures import (
    EXACT,
    GRADIENT,
    HINTS,
    SKEW,
    STILL,
    Worst,
    definiteness,
    joint_line,
    pose_text,
    relative,
)
from robodyn.checks.sampling import sample_positions
from robodyn.findings import Finding
from robodyn.model import symmetric

if TYPE_CHECKING:
    from robodyn.model import RobotModel

RATE_STEP = 1e-3  # [s] of motion along q̇ for the central differences of M(q)
UNPHYSICAL = "links with invalid inertia (I001–I003) make the model unphysical"


def check_dynamics(target: Target) -> Iterator[Finding]:
    """D001–D011 on the target's model; the numbers go to `target.evidence`.

    Evidence: "spectrum" (eigenvalues of M per sampled pose), "poses", "measured" (each
    quantity's largest value), "where" (its pose), "tolerances", "gravity", and
    "skipped" (diagnostic → why it was not judged).
    """
    robot = target.robot
    if robot is None:
        return
    options = target.options
    worst = Worst()
    poses = sample_positions(robot, options.samples, options.seed)
    evidence = target.evidence
    evidence["tolerances"] = {"exact": EXACT, "skew": SKEW, "gradient": GRADIENT,
                              "still": STILL, "condition": options.condition_limit,
                              "drift": options.drift_limit}
    evidence["gravity"] = tuple(float(v) for v in options.gravity)
    skipped = evidence.setdefault("skipped", {})
    spectrum = []
    for index, positions in enumerate(poses):
        sample = _sample(target, positions, np.random.default_rng(options.seed + 1 + index),
                         worst)
        if sample is None:
            skipped["all"] = f"M(q) overflows to non-finite values at {pose_text(positions)}"
            yield target.finding(
                "D002", None, f"at {pose_text(positions)}, M(q) overflows to non-finite "
                "values: the masses, inertias or lengths are absurdly large", HINTS["D002"])
            return  # nothing else can be judged on this model
        spectrum.append(sample)
    evidence["spectrum"] = np.array(spectrum)
    evidence["poses"] = poses
    evidence["measured"] = worst.measured
    evidence["where"] = worst.where
    entries = worst.entries
    if target.invalid:  # identities of physical models say nothing about invalid inertias
        entries = {rule: entry for rule, entry in entries.items() if rule in ("D002", "D003")}
        skipped["identities"] = f"not judged: {UNPHYSICAL}, so its identities say nothing"
    for rule, (_, message, subject) in entries.items():
        yield target.finding(rule, subject, message, HINTS[rule], joint_line(target, subject))
    yield from _gravity_direction(target)
    yield from check_coupled(target, poses)
    if "D002" in entries:  # no simulation of a singular model
        skipped["simulation"] = "not simulated: M(q) is not positive definite (D002)"
    elif target.invalid:
        skipped["simulation"] = f"not simulated: {UNPHYSICAL}"
    else:
        yield from check_energy_drift(target)


def _sample(target: Target, positions: np.ndarray, rng: np.random.Generator,
            worst: Worst) -> np.ndarray | None:
    """Judge one configuration; its eigenvalues of M, or None if M is not finite."""
    robot = target.robot
    assert robot is not None
    model, data = robot.model, robot.data
    n = model.nv
    q = robot.configuration(positions)
    v, a = rng.uniform(-1, 1, (2, n))
    M = symmetric(pin.crba(model, data, q))
    if not np.isfinite(M).all():
        return None
    eigenvalues = _mass_matrix_checks(target, q, positions, M, worst)
    energy = pin.computeKineticEnergy(model, data, q, v)
    quadratic = 0.5 * v @ M @ v
    error = abs(energy - quadratic) / max(abs(quadratic), 1e-12)
    worst.measure("kinetic_energy_error", error, positions)
    if error > EXACT:
        worst.note("D004", error, f"at {pose_text(positions)}, ½ q̇ᵀ M q̇ = {quadratic:.6g} J but "
                   f"the kinetic energy is {energy:.6g} J")
    elif not energy > 0:  # the two agree, on an energy that is not positive
        worst.note("D004", error, f"at {pose_text(positions)}, the kinetic energy at a random "
                   f"q̇ ({energy:.6g} J, as ½ q̇ᵀ M q̇) is not positive: M is singular or "
                   "indefinite")
    C = np.array(pin.computeCoriolisMatrix(model, data, q, v))
    dM = _mass_matrix_rate(robot, q, v)
    N = dM - 2 * C
    scale = float(np.abs(dM).max() + np.abs(C).max()) + 1e-6 * float(
        np.abs(M).max() * np.abs(v).max())
    skew = float(np.abs(N + N.T).max()) / max(scale, 1e-300)
    worst.measure("skew_residual", skew, positions)
    if skew > SKEW:
        worst.note("D005", skew, f"at {pose_text(positions)}, Ṁ − 2C is not skew-symmetric "
                   f"(|N + Nᵀ| is {skew:.3g} of |Ṁ| + |C|)")
    g = np.array(pin.computeGeneralizedGravity(model, data, q))
    rnea = np.array(pin.rnea(model, data, q, v, a))
    error = relative(rnea, M @ a + C @ v + g)
    worst.measure("rnea_residual", error, positions)
    if error > EXACT:
        worst.note("D006", error, f"at {pose_text(positions)}, RNEA and M q̈ + C q̇ + g differ by "
                   f"{error:.3g} relative")
    zero = np.zeros(n)
    static = np.array(pin.rnea(model, data, q, zero, zero))
    error = relative(static, g)
    worst.measure("static_residual", error, positions)
    if error > EXACT:
        worst.note("D007", error, f"at {pose_text(positions)}, RNEA at rest and g(q) differ by "
                   f"{error:.3g} relative")
    with target.gravity_off() as (still, still_data):
        drift = float(np.abs(pin.aba(still, still_data, q, zero, zero)).max())
    worst.measure("zero_gravity_acceleration", drift, positions)
    if drift > STILL:
        worst.note("D008", drift, f"at {pose_text(positions)}, with gravity off a robot at rest "
                   f"accelerates ({drift:.3g} rad/s² or m/s²)")
    _gradient_check(target, q, positions, g, worst)
    return eigenvalues


def _mass_matrix_rate(robot: RobotModel, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Ṁ = dM/dt along q̇ by Richardson-extrapolated central differences of CRBA.

    Four CRBA calls; truncation O(h⁴) and rounding O(ε/h) both far below the SKEW
    tolerance for h = RATE_STEP.
    """
    model, data = robot.model, robot.data
    h = RATE_STEP

    def at(step: float) -> np.ndarray:
        return symmetric(pin.crba(model, data, pin.integrate(model, q, step * v)))

    near = at(h) - at(-h)
    far = at(2 * h) - at(-2 * h)
    return (8 * near - far) / (12 * h)


def _mass_matrix_checks(target: Target, q: np.ndarray, positions: np.ndarray,
                        M: np.ndarray, worst: Worst) -> np.ndarray:
    """D001 (M from RNEA columns symmetric, equal to CRBA's M), D002 (Cholesky), D003."""
    robot = target.robot
    assert robot is not None
    model, data = robot.model, robot.data
    n = model.nv
    zero = np.zeros(n)
    g = np.array(pin.rnea(model, data, q, zero, zero))
    columns = np.column_stack([np.array(pin.rnea(model, data, q, zero, e)) - g
                               for e in np.eye(n)])
    asymmetry = relative(columns, columns.T)
    mismatch = relative(columns, M)
    worst.measure("asymmetry", asymmetry, positions)
    worst.measure("crba_mismatch", mismatch, positions)
    if max(asymmetry, mismatch) > EXACT:
        worst.note("D001", max(asymmetry, mismatch), f"at {pose_text(positions)}, M from RNEA is "
                   f"asymmetric by {asymmetry:.3g} and differs from CRBA's by {mismatch:.3g} "
                   "(relative)")
    return definiteness(target, M, positions, worst, target.pin_names, "")


def _gradient_check(target: Target, q: np.ndarray, positions: np.ndarray, g: np.ndarray,
                    worst: Worst) -> None:
    """D009: g(q) = ∂V/∂q by central differences of Pinocchio's potential energy.

    Measures the relative error of g(q) against ∂V/∂q ("gravity_gradient_error") and,
    to show the test tells the signs apart, against −∂V/∂q ("gravity_gradient_flipped").
    """
    robot = target.robot
    assert robot is not None
    model, data = robot.model, robot.data
    step = 1e-6
    gradient = np.empty(model.nv)
    e = np.zeros(model.nv)
    for i in range(model.nv):
        e[i] = step
        up = pin.computePotentialEnergy(model, data, pin.integrate(model, q, e))
        down = pin.computePotentialEnergy(model, data, pin.integrate(model, q, -e))
        e[i] = 0.0
        gradient[i] = (up - down) / (2 * step)
    mass = sum(inertia.mass for inertia in model.inertias)
    scale = max(float(np.abs(g).max()), mass * float(np.linalg.norm(model.gravity.linear))
                * 1e-3, 1e-9)
    error = float(np.abs(gradient - g).max()) / scale
    worst.measure("gravity_gradient_error", error, positions)
    worst.measure("gravity_gradient_flipped", float(np.abs(gradient + g).max()) / scale,
                  positions)
    if error > GRADIENT:
        flipped = np.allclose(gradient, -g, rtol=1e-3, atol=1e-4 * scale)
        worst.note("D009", error, f"at {pose_text(positions)}, g(q) is not the gradient of the "
                   "potential energy" + (" but its negative: the gravity convention is flipped"
                                         if flipped else f" (off by {error:.3g} relative)"))


def _gravity_direction(target: Target) -> Iterator[Finding]:
    """D009: gravity with an upward component makes a released robot fall upward."""
    gravity = np.asarray(target.options.gravity, dtype=float)
    if gravity[2] > 0:
        yield target.finding(
            "D009", None, f"gravity {', '.join(f'{v:g}' for v in gravity)} m/s² points up "
            "(+z): world z points up (REP 103), so a robot released from rest would gain "
            "potential energy as it falls upward", "give gravity as the vector it is: "
            "\"0 0 -9.81\"")
