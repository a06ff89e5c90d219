"""Engineering diagnostics of the model, over configurations sampled within the limits.

Each check is one finding per robot at most: the worst sample, with its numbers. Every
measured number is kept as evidence (`Target.evidence`) for reports, pass or fail. The
identities are judged on Pinocchio's model with every joint independent (its energy
algorithms refuse mimic joints); a robot with mimic joints also has its coupled model,
Gᵀ M G, judged (D011).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from robodyn.checks.context import Target
from robodyn.checks.sampling import joint_ranges, sample_positions
from robodyn.checks.simulation import simulate
from robodyn.dynamics.terms import symmetric
from robodyn.findings import Finding

EXACT = 1e-9  # relative agreement of identities that hold to rounding
SKEW = 1e-6  # Ṁ − 2C with Ṁ by Richardson differences of CRBA: a real defect is O(1)
RATE_STEP = 1e-3  # [s] of motion along q̇ for the central differences of M(q)


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    scale = max(float(np.abs(a).max(initial=0)), float(np.abs(b).max(initial=0)), 1e-12)
    return float(np.abs(a - b).max(initial=0)) / scale


def _pose(values: np.ndarray) -> str:
    return "q = (" + ", ".join(f"{v:.3g}" for v in values) + ")"


class _Worst:
    """The worst sample of each rule, and every rule's largest measured number."""

    def __init__(self) -> None:
        self.entries: dict[str, tuple[float, str, str | None]] = {}
        self.measured: dict[str, float] = {}

    def measure(self, name: str, value: float) -> None:
        self.measured[name] = max(self.measured.get(name, -np.inf), float(value))

    def note(self, rule: str, score: float, message: str, subject: str | None = None) -> None:
        if rule not in self.entries or score > self.entries[rule][0]:
            self.entries[rule] = (score, message, subject)


def check_dynamics(target: Target) -> Iterator[Finding]:
    """D001–D011 on the target's model."""
    robot = target.robot
    if robot is None:
        return
    options = target.options
    worst = _Worst()
    poses = sample_positions(robot, options.samples, options.seed)
    spectrum = []
    for index, positions in enumerate(poses):
        sample = _sample(target, positions, np.random.default_rng(options.seed + 1 + index),
                         worst)
        if sample is None:
            yield target.finding(
                "D002", None, f"at {_pose(positions)}, M(q) overflows to non-finite values: "
                "the masses, inertias or lengths are absurdly large", _HINTS["D002"])
            return  # nothing else can be judged on this model
        spectrum.append(sample)
    target.evidence["spectrum"] = np.array(spectrum)
    target.evidence["poses"] = poses
    target.evidence["measured"] = worst.measured
    entries = worst.entries
    if target.invalid:  # identities of physical models say nothing about invalid inertias
        entries = {rule: entry for rule, entry in entries.items() if rule in ("D002", "D003")}
    for rule, (_, message, subject) in entries.items():
        line = _line(target, subject)
        yield target.finding(rule, subject, message, _HINTS[rule], line)
    yield from _gravity_direction(target)
    yield from _coupled(target, poses)
    if "D002" not in entries and not target.invalid:  # no simulation of a singular model
        yield from _energy_drift(target)


def _line(target: Target, subject: str | None) -> int | None:
    """The line of a joint a finding concerns (None for the base or the whole robot)."""
    if subject is None or subject.startswith("base_"):
        return None
    return target.description.joint(subject).line


def _sample(target: Target, positions: np.ndarray, rng: np.random.Generator,
            worst: _Worst) -> np.ndarray | None:
    """Judge one configuration; its eigenvalues of M, or None if M is not finite."""
    import pinocchio as pin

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
    worst.measure("kinetic_energy_error", error)
    if not energy > 0 or error > EXACT:
        worst.note("D004", error, f"at {_pose(positions)}, ½ q̇ᵀ M q̇ = {quadratic:.6g} J but "
                   f"the kinetic energy is {energy:.6g} J")
    C = np.array(pin.computeCoriolisMatrix(model, data, q, v))
    dM = _mass_matrix_rate(robot, q, v)
    N = dM - 2 * C
    scale = float(np.abs(dM).max() + np.abs(C).max()) + 1e-6 * float(
        np.abs(M).max() * np.abs(v).max())
    skew = float(np.abs(N + N.T).max()) / max(scale, 1e-300)
    worst.measure("skew_residual", skew)
    if skew > SKEW:
        worst.note("D005", skew, f"at {_pose(positions)}, Ṁ − 2C is not skew-symmetric "
                   f"(|N + Nᵀ| is {skew:.3g} of |Ṁ| + |C|)")
    g = np.array(pin.computeGeneralizedGravity(model, data, q))
    rnea = np.array(pin.rnea(model, data, q, v, a))
    error = _relative(rnea, M @ a + C @ v + g)
    worst.measure("rnea_residual", error)
    if error > EXACT:
        worst.note("D006", error, f"at {_pose(positions)}, RNEA and M q̈ + C q̇ + g differ by "
                   f"{error:.3g} relative")
    zero = np.zeros(n)
    static = np.array(pin.rnea(model, data, q, zero, zero))
    error = _relative(static, g)
    worst.measure("static_residual", error)
    if error > EXACT:
        worst.note("D007", error, f"at {_pose(positions)}, RNEA at rest and g(q) differ by "
                   f"{error:.3g} relative")
    still = target.still_model()
    drift = float(np.abs(pin.aba(still[0], still[1], q, zero, zero)).max())
    worst.measure("zero_gravity_acceleration", drift)
    if drift > 1e-9:
        worst.note("D008", drift, f"at {_pose(positions)}, with gravity off a robot at rest "
                   f"accelerates ({drift:.3g} rad/s² or m/s²)")
    _gradient_check(target, q, positions, g, worst)
    return eigenvalues


def _mass_matrix_rate(robot: Any, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Ṁ = dM/dt along q̇ by Richardson-extrapolated central differences of CRBA.

    Four CRBA calls; truncation O(h⁴) and rounding O(ε/h) both far below the SKEW
    tolerance for h = RATE_STEP.
    """
    import pinocchio as pin

    model, data = robot.model, robot.data
    h = RATE_STEP

    def at(step: float) -> np.ndarray:
        return symmetric(pin.crba(model, data, pin.integrate(model, q, step * v)))

    near = at(h) - at(-h)
    far = at(2 * h) - at(-2 * h)
    return (8 * near - far) / (12 * h)


def _mass_matrix_checks(target: Target, q: np.ndarray, positions: np.ndarray,
                        M: np.ndarray, worst: _Worst) -> np.ndarray:
    """D001 (M from RNEA columns symmetric, equal to CRBA's M), D002 (Cholesky), D003."""
    import pinocchio as pin

    robot = target.robot
    assert robot is not None
    model, data = robot.model, robot.data
    n = model.nv
    zero = np.zeros(n)
    g = np.array(pin.rnea(model, data, q, zero, zero))
    columns = np.column_stack([np.array(pin.rnea(model, data, q, zero, e)) - g
                               for e in np.eye(n)])
    asymmetry = _relative(columns, columns.T)
    mismatch = _relative(columns, M)
    worst.measure("asymmetry", max(asymmetry, mismatch))
    if max(asymmetry, mismatch) > EXACT:
        worst.note("D001", max(asymmetry, mismatch), f"at {_pose(positions)}, M from RNEA is "
                   f"asymmetric by {asymmetry:.3g} and differs from CRBA's by {mismatch:.3g} "
                   "(relative)")
    eigenvalues = _definiteness(target, M, positions, worst, target.pin_names, "")
    return eigenvalues


def _definiteness(target: Target, M: np.ndarray, positions: np.ndarray, worst: _Worst,
                  names: list[str], which: str) -> np.ndarray:
    """D002 (Cholesky) and D003 (condition number) of a mass matrix; its eigenvalues."""
    eigenvalues, vectors = np.linalg.eigh(M)
    weakest = names[int(np.argmax(np.abs(vectors[:, 0])))]
    key = "coupled_" if which else ""
    worst.measure(f"{key}min_eigenvalue_negated", -eigenvalues[0])
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        worst.note("D002", -eigenvalues[0], f"at {_pose(positions)}, M{which} is not "
                   f"positive definite: smallest eigenvalue {eigenvalues[0]:.3g}, mostly along "
                   f"joint '{weakest}'", weakest)
        return eigenvalues
    condition = eigenvalues[-1] / eigenvalues[0]
    worst.measure(f"{key}condition", condition)
    if condition > target.options.condition_limit:
        worst.note("D003", condition, f"at {_pose(positions)}, M{which} has condition number "
                   f"{condition:.3g} (smallest eigenvalue {eigenvalues[0]:.3g}, mostly along "
                   f"joint '{weakest}'), above {target.options.condition_limit:.3g}", weakest)
    return eigenvalues


def _gradient_check(target: Target, q: np.ndarray, positions: np.ndarray, g: np.ndarray,
                    worst: _Worst) -> None:
    """D009: g(q) = ∂V/∂q by central differences of Pinocchio's potential energy."""
    import pinocchio as pin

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
    worst.measure("gravity_gradient_error", error)
    if error > 1e-4:
        flipped = np.allclose(gradient, -g, rtol=1e-3, atol=1e-4 * scale)
        worst.note("D009", error, f"at {_pose(positions)}, g(q) is not the gradient of the "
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


def _coupled(target: Target, poses: np.ndarray) -> Iterator[Finding]:
    """D011 (and D002/D003 of the coupled model) for robots with mimic joints."""
    from robodyn.errors import RobodynError
    from robodyn.model import build_model

    description = target.description
    if target.robot is None or not any(j.mimic and j.type != "fixed"
                                       for j in description.joints):
        return
    try:
        coupled = build_model(description, gravity=target.options.gravity)
    except RobodynError as exc:
        yield target.finding("D011", None, f"the mimic joints cannot be coupled ({exc.message}"
                             "); every joint was judged independent", _HINTS["D011"])
        return
    if not coupled.mimics:
        return
    import pinocchio as pin

    worst = _Worst()
    independent = target.robot
    for positions in poses:
        full = _full_positions(coupled, independent, positions)
        q = independent.configuration(full)
        M = coupled.reduce_matrix(symmetric(pin.crba(independent.model, independent.data, q)))
        _definiteness(target, M, positions, worst, coupled.names, " of the coupled model")
    for rule, (_, message, subject) in worst.entries.items():
        yield target.finding(rule, subject, message, _HINTS[rule], _line(target, subject))
    target.evidence["coupled"] = worst.measured
    followers = ", ".join(f"{m.name} = {m.multiplier:g}·{coupled.joints[m.driver or 0].name}"
                          f"{f' + {m.offset:g}' if m.offset else ''}" for m in coupled.mimics)
    condition = worst.measured.get("coupled_condition")
    measured = ("" if condition is None else
                f"; its mass matrix Gᵀ M G has condition number up to {condition:.3g}")
    yield target.finding(
        "D011", None, f"{len(coupled.mimics)} mimic joint{'s' * (len(coupled.mimics) > 1)} "
        f"({followers}): D001–D010 judged the model with every joint independent; the "
        f"coupled model was judged over the same {len(poses)} poses{measured}",
        _HINTS["D011"])


def _full_positions(coupled: Any, independent: Any, positions: np.ndarray) -> np.ndarray:
    """Positions of every joint (the independent model's order) for a sampled pose of
    the independent model, with each mimic joint moved to follow its driver."""
    values = dict(zip(independent.names, positions, strict=True))
    for mimic in coupled.mimics:
        driver = coupled.joints[mimic.driver].name
        values[mimic.name] = mimic.multiplier * values[driver] + mimic.offset
    return np.array([values[name] for name in independent.names])


def _energy_drift(target: Target) -> Iterator[Finding]:
    """D010: relative energy drift of an unforced, frictionless simulation from rest."""
    assert target.robot is not None
    options = target.options
    start = sample_positions(target.robot, 1, options.seed)[0]
    run = simulate(target.robot, start, options.integrator, options.dt, options.duration,
                   options.lock)
    target.evidence["simulation"] = run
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
    "D011": "nothing to do: a note on what was judged; the calculations use the coupled "
            "model",
}
