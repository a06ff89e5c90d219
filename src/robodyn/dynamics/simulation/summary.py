"""The summary of a simulated run: errors, settling, torques against limits, energy.

Per joint: the final and largest error |q_d − q|, the settling time, the closed loop's
linearised ω_n and ζ (pd-gravity, computed-torque), the peak torque against the effort
limit and, with saturation, how many rows were clipped. The settling time of a joint is
the time from the start after which |e(t)| stays within 2 % of |e(0)|; it is undefined
(—) when e(0) = 0 or when the error has not settled by the end of the run. Exceeded
velocity limits and crossed position limits are warnings, and so is a joint that static
friction held at rest in more than 5 % of the rows while its aim moved (the controller
did not break it away); one that ends held short of a fixed target is a note. For an
unforced run without friction or wrench, the energy drift is measured as check's rule
D010 measures it.
"""

from __future__ import annotations

import numpy as np

from robodyn.dynamics.simulation.loop import Run
from robodyn.results import Column, Result, column
from robodyn.values import units

SETTLING_BAND = 0.02  # of the initial error
ENERGY_DRIFT_LIMIT = 1e-4  # check's default drift-limit (rule D010)
STUCK_SHARE = 0.05  # of the rows: more held while the aim moves is warned of


def settling_times(t: np.ndarray, error: np.ndarray, band: float = SETTLING_BAND
                   ) -> np.ndarray:
    """Per joint, the time [s] from t[0] after which |e| stays within band·|e(0)|.

    Args:
        t: times (N,) [s]; error: (N, n).

    Returns:
        (n,), NaN where e(0) = 0 or the error is outside the band at the end.
    """
    magnitude = np.abs(error)
    result = np.full(error.shape[1], np.nan)
    for i in range(error.shape[1]):
        limit = band * magnitude[0, i]
        if limit == 0 or magnitude[-1, i] > limit:
            continue
        outside = np.flatnonzero(magnitude[:, i] > limit)
        result[i] = 0.0 if outside.size == 0 else t[outside[-1] + 1] - t[0]
    return result


def energy_drift(run: Run) -> float:
    """max |E(t) − E(0)| over the largest kinetic energy (0 when nothing moves)."""
    total = run.energy
    peak = float(run.kinetic.max())
    return float(np.abs(total - total[0]).max()) / peak if peak > 1e-12 else 0.0


def summarise(run: Run, linear: tuple[np.ndarray, np.ndarray] | None = None,
              conservative: bool = False) -> Result:
    """The run's summary as a Result (command "simulate"), with its warnings.

    Args:
        run: the simulated run.
        linear: (ω_n [rad/s], ζ) of the linearised closed loop per joint, or None.
        conservative: whether nothing but gravity does work (no torque, friction or
            wrench): then the energy drift is measured and judged.
    """
    n = len(run.joints)
    position = [units.LENGTH if p else units.ANGLE for p in run.prismatic]
    torque = [units.FORCE if p else units.TORQUE for p in run.prismatic]
    columns = _error_columns(run, position)
    if linear is not None:
        columns += [column("natural_frequency", "ω_n", linear[0], [units.ANGULAR_VELOCITY] * n),
                    column("damping_ratio", "ζ", linear[1], [units.NUMBER] * n)]
    peak = np.abs(run.tau).max(axis=0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ratio = peak / run.limits.effort  # inf beside a subnormal limit
    columns += [column("peak_tau", "peak |τ|", peak, torque),
                column("effort_limit", "limit", run.limits.effort, torque, given=True),
                column("peak_effort_ratio", "peak/limit", ratio, [units.NUMBER] * n)]
    if run.saturate:
        columns.append(column("saturated", "saturated", run.saturated.sum(axis=0),
                              [units.NUMBER] * n))
    result = Result("simulate", "", list(run.joints), columns)
    scale = float(np.abs(run.energy).max()) + float(np.abs(run.potential).max())
    result.info.update(samples=len(run.t), duration=float(run.t[-1] - run.t[0]),
                       energy_start=_rounded(run.energy[0], scale),
                       energy_end=_rounded(run.energy[-1], scale))
    exceeded = _limit_warnings(run, result, torque)
    _stiction_warnings(run, result)
    if conservative:
        drift = energy_drift(run)
        result.info["energy_drift"] = drift
        if drift > ENERGY_DRIFT_LIMIT:
            result.warnings.append(
                f"the energy drifts {drift:.3g} relative to the largest kinetic energy, more "
                f"than check's limit {ENERGY_DRIFT_LIMIT:g} (D010): use a smaller --dt or "
                "--integrator rk4")
    result.info["limits_exceeded"] = exceeded
    return result


def _rounded(value: float, scale: float) -> float:
    """A value, or 0 where it is rounding noise (below 1e-12 of `scale`)."""
    return 0.0 if abs(value) <= 1e-12 * scale else float(value)


def _error_columns(run: Run, position: list[units.Kind]) -> list[Column]:
    """q(T) without an aim; else the final and largest error and the settling time."""
    n = len(run.joints)
    error = run.error
    if error is None:
        return [column("q_final", "q(T)", run.q[-1], position)]
    return [column("final_error", "final |e|", np.abs(error[-1]), position),
            column("max_error", "max |e|", np.abs(error).max(axis=0), position),
            column("settling_time", "settling 2 %", settling_times(run.t, error),
                   [units.TIME] * n)]


def _limit_warnings(run: Run, result: Result, torque: list[units.Kind]) -> bool:
    """Warnings for exceeded effort and velocity limits and crossed position limits;
    notes for saturation. Returns whether a limit was exceeded."""
    rows, exceeded = len(run.t), False
    limits = run.limits
    with np.errstate(invalid="ignore"):
        over_effort = np.abs(run.tau) > limits.effort * (1 + 1e-12)
        over_speed = np.abs(run.qd) > limits.velocity
    outside = (run.q < limits.lower) | (run.q > limits.upper)
    for i, name in enumerate(run.joints):
        unit = torque[i].pretty
        if run.saturate and run.saturated[:, i].any():
            first = run.t[np.argmax(run.saturated[:, i])]
            result.notes.append(f"joint '{name}': τ saturated at ±{limits.effort[i]:g} {unit} "
                                f"in {run.saturated[:, i].sum()} of {rows} rows (first at "
                                f"t = {first:g} s)")
        if over_effort[:, i].any():
            exceeded = True
            first = run.t[np.argmax(over_effort[:, i])]
            result.warnings.append(
                f"joint '{name}': |τ| exceeds its effort limit {limits.effort[i]:g} {unit} in "
                f"{over_effort[:, i].sum()} of {rows} rows (first at t = {first:g} s); "
                "--saturate would clip it")
        if over_speed[:, i].any():
            exceeded = True
            speed = "m/s" if run.prismatic[i] else "rad/s"
            result.warnings.append(
                f"joint '{name}': |q̇| exceeds its velocity limit {limits.velocity[i]:g} "
                f"{speed} in {over_speed[:, i].sum()} of {rows} rows (peak "
                f"{np.abs(run.qd[:, i]).max():.4g})")
        if outside[:, i].any():
            exceeded = True
            first = int(np.argmax(outside[:, i]))
            side = "lower" if run.q[first, i] < limits.lower[i] else "upper"
            bound = limits.lower[i] if side == "lower" else limits.upper[i]
            length = "m" if run.prismatic[i] else "rad"
            result.warnings.append(
                f"joint '{name}' crosses its {side} limit {bound:g} {length} at t = "
                f"{run.t[first]:g} s (outside in {outside[:, i].sum()} of {rows} rows); the "
                "simulation does not stop at limits")
    return exceeded


def _stiction_warnings(run: Run, result: Result) -> None:
    """A warning per joint that static friction held at rest in more than `STUCK_SHARE`
    of the rows while its aim moved; a note per joint that ends held away from a fixed
    aim (its steady error is friction's dead band)."""
    if run.desired is None or not run.stuck.any():
        return
    rows = len(run.t)
    moving = np.zeros_like(run.stuck)
    moving[:-1] = run.desired[1:] != run.desired[:-1]  # the aim moves on from this row
    held = run.stuck & moving
    error = np.abs(run.desired - run.q)
    for i, name in enumerate(run.joints):
        length = "m" if run.prismatic[i] else "rad"
        count = int(held[:, i].sum())
        if count > STUCK_SHARE * rows:
            first = run.t[np.argmax(held[:, i])]
            result.warnings.append(
                f"joint '{name}': static friction held it at rest in {count} of {rows} rows "
                f"while its reference moved (first at t = {first:g} s; max |e| "
                f"{error[:, i].max():.4g} {length}): its Coulomb friction is not overcome")
        elif not moving[:, i].any() and run.stuck[-1, i] and error[-1, i] > 0:
            result.notes.append(
                f"joint '{name}' ends held by static friction {error[-1, i]:.4g} {length} "
                "from its target")
