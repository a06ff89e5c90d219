"""Engineering diagnostics of the model, over configurations sampled within the limits.

Each check is one finding per robot at most: the worst sample, with its numbers.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from robodyn.checks.context import Target
from robodyn.checks.sampling import joint_ranges, sample_positions
from robodyn.checks.simulation import simulate
from robodyn.dynamics import mass_matrix
from robodyn.findings import Finding
from robodyn.state import configuration

EXACT = 1e-9  # relative agreement of identities that hold to rounding
SKEW = 1e-6  # Ṁ − 2C from RNEA derivatives: rounding accumulates, a real defect is O(1)


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    scale = max(float(np.abs(a).max(initial=0)), float(np.abs(b).max(initial=0)), 1e-12)
    return float(np.abs(a - b).max(initial=0)) / scale


def _pose(values: np.ndarray) -> str:
    return "q = (" + ", ".join(f"{v:.3g}" for v in values) + ")"


def check_dynamics(target: Target) -> Iterator[Finding]:
    """D001–D010 on the target's model."""
    robot = target.robot
    if robot is None:
        return
    import pinocchio as pin

    options = target.options
    rng = np.random.default_rng(options.seed + 1)
    worst: dict[str, tuple[float, str, str | None]] = {}

    def note(rule: str, score: float, message: str, subject: str | None = None) -> None:
        if rule not in worst or score > worst[rule][0]:
            worst[rule] = (score, message, subject)

    model, data = robot.model, robot.data
    still = model.copy()
    still.gravity.linear = np.zeros(3)
    still_data = still.createData()
    n = len(robot.joints)
    for positions in sample_positions(robot, options.samples, options.seed):
        q = configuration(robot, positions)
        v, a = rng.uniform(-1, 1, (2, n))
        M = mass_matrix(robot, positions)
        if not np.isfinite(M).all():
            yield target.finding(
                "D002", None, f"at {_pose(positions)}, M(q) overflows to non-finite values: "
                "the masses, inertias or lengths are absurdly large", _HINTS["D002"])
            return  # nothing else can be judged on this model
        _mass_matrix_checks(robot, q, positions, M, note, options.condition_limit)
        energy = pin.computeKineticEnergy(model, data, q, v)
        quadratic = 0.5 * v @ M @ v
        if not energy > 0 or abs(energy - quadratic) > EXACT * max(abs(quadratic), 1e-12):
            note("D004", abs(energy - quadratic), f"at {_pose(positions)}, ½ q̇ᵀ M q̇ = "
                 f"{quadratic:.6g} J but the kinetic energy is {energy:.6g} J")
        dM = _mass_matrix_rate(model, data, q, v)
        C = np.array(pin.computeCoriolisMatrix(model, data, q, v))
        N = dM - 2 * C
        # Ṁ from RNEA derivatives carries rounding of up to ~1e-12 |M| |q̇|, and a real
        # violation is of the order of |Ṁ| ~ |M| |q̇|: judge relative to at least 1e-6 of it
        scale = float(np.abs(dM).max() + np.abs(C).max()) + 1e-6 * float(
            np.abs(M).max() * np.abs(v).max())
        skew = float(np.abs(N + N.T).max()) / max(scale, 1e-300)
        if skew > SKEW:
            note("D005", skew, f"at {_pose(positions)}, Ṁ − 2C is not skew-symmetric "
                 f"(|N + Nᵀ| is {skew:.3g} of |Ṁ| + |C|)")
        g = np.array(pin.computeGeneralizedGravity(model, data, q))
        rnea = np.array(pin.rnea(model, data, q, v, a))
        error = _relative(rnea, M @ a + C @ v + g)
        if error > EXACT:
            note("D006", error, f"at {_pose(positions)}, RNEA and M q̈ + C q̇ + g differ by "
                 f"{error:.3g} relative")
        static = np.array(pin.rnea(model, data, q, np.zeros(n), np.zeros(n)))
        error = _relative(static, g)
        if error > EXACT:
            note("D007", error, f"at {_pose(positions)}, RNEA at rest and g(q) differ by "
                 f"{error:.3g} relative")
        drift = np.abs(pin.aba(still, still_data, q, np.zeros(n), np.zeros(n))).max()
        if drift > 1e-9:
            note("D008", drift, f"at {_pose(positions)}, with gravity off a robot at rest "
                 f"accelerates ({drift:.3g} rad/s² or m/s²)")
        _gradient_check(robot, q, positions, g, note)
    if target.invalid:  # identities of physical models say nothing about invalid inertias
        worst = {rule: entry for rule, entry in worst.items() if rule in ("D002", "D003")}
    for rule, (_, message, subject) in worst.items():
        line = None if subject is None else target.description.joint(subject).line
        yield target.finding(rule, subject, message, _HINTS[rule], line)
    yield from _gravity_direction(target)
    if "D002" not in worst and not target.invalid:  # no simulation of a singular model
        yield from _energy_drift(target)


def _mass_matrix_rate(model: Any, data: Any, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Ṁ = Σ_k ∂M/∂q_k q̇_k, exactly: column j is ∂(M e_j)/∂q · q̇ from RNEA derivatives."""
    import pinocchio as pin

    n = model.nv
    zero = np.zeros(n)
    gravity_rate = np.array(pin.computeRNEADerivatives(model, data, q, zero, zero)[0]) @ v
    columns = [np.array(pin.computeRNEADerivatives(model, data, q, zero, e)[0]) @ v
               - gravity_rate for e in np.eye(n)]
    return np.column_stack(columns)


def _mass_matrix_checks(robot: Any, q: np.ndarray, positions: np.ndarray, M: np.ndarray,
                        note: Any, condition_limit: float) -> None:
    """D001 (M from RNEA columns symmetric, equal to CRBA's M), D002 (Cholesky), D003."""
    import pinocchio as pin

    model, data = robot.model, robot.data
    n = len(robot.joints)
    g = np.array(pin.rnea(model, data, q, np.zeros(n), np.zeros(n)))
    columns = np.column_stack([np.array(pin.rnea(model, data, q, np.zeros(n), e)) - g
                               for e in np.eye(n)])
    asymmetry = _relative(columns, columns.T)
    mismatch = _relative(columns, M)
    if max(asymmetry, mismatch) > EXACT:
        note("D001", max(asymmetry, mismatch), f"at {_pose(positions)}, M from RNEA is "
             f"asymmetric by {asymmetry:.3g} and differs from CRBA's by {mismatch:.3g} "
             "(relative)")
    eigenvalues, vectors = np.linalg.eigh(M)
    weakest = robot.joints[int(np.argmax(np.abs(vectors[:, 0])))].name
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        note("D002", -eigenvalues[0], f"at {_pose(positions)}, M is not positive "
             f"definite: smallest eigenvalue {eigenvalues[0]:.3g}, mostly along joint "
             f"'{weakest}'", weakest)
        return
    condition = eigenvalues[-1] / eigenvalues[0]
    if condition > condition_limit:
        note("D003", condition, f"at {_pose(positions)}, M has condition number "
             f"{condition:.3g} (smallest eigenvalue {eigenvalues[0]:.3g}, mostly along "
             f"joint '{weakest}'), above {condition_limit:.3g}", weakest)


def _gradient_check(robot: Any, q: np.ndarray, positions: np.ndarray, g: np.ndarray,
                    note: Any) -> None:
    """D009: g(q) = ∂V/∂q by central differences of Pinocchio's potential energy."""
    import pinocchio as pin

    model, data = robot.model, robot.data
    step = 1e-6
    gradient = np.empty(len(robot.joints))
    for i in range(len(robot.joints)):
        e = np.zeros(len(robot.joints))
        e[i] = step
        up = pin.computePotentialEnergy(model, data, pin.integrate(model, q, e))
        down = pin.computePotentialEnergy(model, data, pin.integrate(model, q, -e))
        gradient[i] = (up - down) / (2 * step)
    mass = sum(inertia.mass for inertia in model.inertias)
    scale = max(float(np.abs(g).max()), mass * float(np.linalg.norm(model.gravity.linear))
                * 1e-3, 1e-9)
    error = float(np.abs(gradient - g).max()) / scale
    if error > 1e-4:
        flipped = np.allclose(gradient, -g, rtol=1e-3, atol=1e-4 * scale)
        note("D009", error, f"at {_pose(positions)}, g(q) is not the gradient of the "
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


def _energy_drift(target: Target) -> Iterator[Finding]:
    """D010: relative energy drift of an unforced, frictionless simulation from rest."""
    assert target.robot is not None
    options = target.options
    start = sample_positions(target.robot, 1, options.seed)[0]
    run = simulate(target.robot, start, options.integrator, options.dt, options.duration,
                   options.lock)
    if run.drift <= options.drift_limit:
        return
    lower, upper = joint_ranges(target.robot)
    ranges = dict(zip(target.robot.names, upper - lower, strict=True))
    flown = [name for name, travel in zip(run.names, run.travel, strict=True)
             if travel > 10 * max(ranges[name], 1.0)]
    away = (f"; joints that fly away: {', '.join(flown)} (lock them with --lock)"
            if flown else "")
    yield target.finding(
        "D010", None, f"an unforced, frictionless {options.integrator} simulation from rest "
        f"at {_pose(start)} ({options.duration:g} s, dt {options.dt:g} s) drifts "
        f"{run.drift:.3g} in energy relative to the largest kinetic energy "
        f"({run.peak_kinetic:.3g} J){away}", _HINTS["D010"])


_HINTS = {
    "D001": "report it: Pinocchio's RNEA and CRBA should agree on any model",
    "D002": "a link with no mass or inertia about the joint's axis makes M singular: give "
            "the bodies below that joint real mass properties",
    "D003": "a very light or very small body on a joint makes M nearly singular: check "
            "its mass and inertia, or lock the joint",
    "D004": "the mass properties are not physical: see the inertia findings",
    "D005": "report it: the Coriolis matrix should satisfy this on any model",
    "D006": "report it: the equation of motion should hold on any model",
    "D007": "report it: RNEA at rest should equal the gravity torques",
    "D008": "report it: without gravity a resting robot stays at rest",
    "D009": "check the gravity vector and its sign convention",
    "D010": "use a smaller --dt, or --integrator rk4; light free joints (fingers) can be "
            "locked with --lock",
}
