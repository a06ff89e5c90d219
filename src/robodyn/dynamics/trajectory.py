"""Inverse dynamics over a trajectory: τ(t) chunk by chunk, and its summary.

The summary gives, per joint, the peak and RMS torque, the peak speed and power, each
against the URDF's effort and velocity limits; exceeded limits are warnings. When the
run has measured torques, it also compares them with the model's
(`dynamics.comparison`: residuals, the share explained, a friction fit, plot series).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from robodyn.dynamics.batch import inverse_dynamics_batch
from robodyn.dynamics.comparison import Comparison
from robodyn.dynamics.run_guard import RunSource, check_inputs, check_torques
from robodyn.dynamics.terms import friction_torques
from robodyn.model import RobotModel
from robodyn.results import Result, column
from robodyn.values import units

if TYPE_CHECKING:
    from robodyn.dynamics.floating_run import FloatingRun
    from robodyn.dynamics.series import Series
    from robodyn.runs.open import Run
    from robodyn.runs.windows import Chunk


class Summary:
    """Per-joint statistics of τ(t) and q̇(t), accumulated chunk by chunk."""

    def __init__(self, robot: RobotModel) -> None:
        n = len(robot.joints)
        self.robot = robot
        self.count = 0
        self.start = self.end = 0.0
        self.peak = np.zeros(n)
        self.peak_time = np.zeros(n)
        self.squares = np.zeros(n)
        self.peak_speed = np.zeros(n)
        self.peak_power = np.zeros(n)
        limit = [(j.effort, j.velocity) for j in robot.joints]
        self.effort = np.array([np.nan if e is None or e <= 0 else e for e, _ in limit])
        self.velocity = np.array([np.nan if v is None or v <= 0 else v for _, v in limit])
        self.over_effort = np.zeros(n, dtype=int)
        self.over_speed = np.zeros(n, dtype=int)
        self.lower = np.array([-np.inf if j.lower is None else j.lower for j in robot.joints])
        self.upper = np.array([np.inf if j.upper is None else j.upper for j in robot.joints])
        self.outside = np.zeros(n, dtype=int)
        self.comparison: Comparison | None = None
        self.body: FloatingRun | None = None

    def add(self, t: np.ndarray, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> None:
        """Fold in rows: times [s], positions, velocities and torques (N, n)."""
        self.outside += ((q < self.lower) | (q > self.upper)).sum(axis=0)
        if self.count == 0:
            self.start = float(t[0])
        self.end = float(t[-1])
        self.count += len(t)
        magnitude = np.abs(tau)
        rows = magnitude.argmax(axis=0)
        better = magnitude[rows, np.arange(tau.shape[1])] > self.peak
        self.peak = np.where(better, magnitude.max(axis=0), self.peak)
        self.peak_time = np.where(better, t[rows], self.peak_time)
        self.squares += (tau**2).sum(axis=0)
        self.peak_speed = np.maximum(self.peak_speed, np.abs(qd).max(axis=0))
        self.peak_power = np.maximum(self.peak_power, np.abs(tau * qd).max(axis=0))
        with np.errstate(invalid="ignore"):
            self.over_effort += (magnitude > self.effort).sum(axis=0)
            self.over_speed += (np.abs(qd) > self.velocity).sum(axis=0)

    def result(self) -> Result:
        """The summary as a Result, with a warning per exceeded limit."""
        joints = self.robot.joints
        n = len(joints)
        torque = [units.FORCE if j.prismatic else units.TORQUE for j in joints]
        speed = [units.VELOCITY if j.prismatic else units.ANGULAR_VELOCITY for j in joints]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            ratio = self.peak / self.effort  # inf beside a subnormal limit
        result = Result("inverse", self.robot.description.name, self.robot.names, [
            column("peak_tau", "peak |τ|", self.peak, torque),
            column("peak_tau_time", "at t", self.peak_time, [units.TIME] * n),
            column("rms_tau", "RMS τ", np.sqrt(self.squares / max(self.count, 1)), torque),
            column("effort_limit", "limit", self.effort, torque, given=True),
            column("peak_effort_ratio", "peak/limit", ratio, [units.NUMBER] * n),
            column("peak_qd", "peak |q̇|", self.peak_speed, speed),
            column("velocity_limit", "q̇ limit", self.velocity, speed, given=True),
            column("peak_power", "peak power", self.peak_power, [units.POWER] * n),
        ])
        result.info.update(samples=self.count, duration=self.end - self.start)
        exceeded = False
        for i, joint in enumerate(joints):
            if self.over_effort[i]:
                exceeded = True
                result.warnings.append(
                    f"joint '{joint.name}': |τ| exceeds its effort limit {self.effort[i]:g} "
                    f"{torque[i].pretty} in {self.over_effort[i]} of {self.count} samples "
                    f"(peak {self.peak[i]:.4g} at t = {self.peak_time[i]:g} s)")
            if self.over_speed[i]:
                exceeded = True
                result.warnings.append(
                    f"joint '{joint.name}': |q̇| exceeds its velocity limit "
                    f"{self.velocity[i]:g} {speed[i].pretty} in {self.over_speed[i]} of "
                    f"{self.count} samples (peak {self.peak_speed[i]:.4g})")
        for i, joint in enumerate(joints):
            if self.outside[i]:
                unit = "m" if joint.prismatic else "rad"
                result.warnings.append(
                    f"joint '{joint.name}' leaves its limits [{self.lower[i]:g}, "
                    f"{self.upper[i]:g}] {unit} in {self.outside[i]} of {self.count} samples; "
                    "computed anyway")
        result.info["limits_exceeded"] = exceeded
        if self.body is not None:
            self.body.describe(result.info, result.warnings)
        if self.comparison is not None:
            result.groups = self.comparison.groups()
            result.notes += (self.comparison.disagreement_notes()
                             + self.comparison.fit_notes())
        return result


def threads() -> int:
    """Worker threads for batches: the machine's cores, at most 8."""
    return max(1, min(os.cpu_count() or 1, 8))


def run_trajectory(robot: RobotModel, chunks: Iterable[Chunk], friction: bool,
                   write: Callable[..., None] | None = None,
                   progress: Callable[[int], None] | None = None,
                   measured: Iterable[str] = (), series: Series | None = None,
                   body: FloatingRun | None = None,
                   source: RunSource | None = None) -> Summary:
    """τ(t) of every chunk of states (Pinocchio's rneaInParallel), written and summarised.

    Args:
        robot: the model.
        chunks: an iterable of `runs.windows.Chunk`.
        friction: whether the URDF friction applies.
        write: called with (t, τ, τ_measured or None) per chunk, or None.
        progress: called with the number of rows done per chunk, or None.
        measured: the joints whose measured torques (`Chunk.tau`) are compared with τ.
        series: a `Series` that also keeps τ(t), q̇(t), power (and τ_meas) for plots, or
            None.
        body: for a floating robot, its `FloatingRun` (the base's motion from the chunks'
            poses; the base wrench or contact forces, passed to `write` last).
        source: the run the chunks come from, for errors.

    Raises:
        InputError: a value not finite or beyond `run_guard.MAX_MAGNITUDE`, naming the
            run's row, time and joint.
        ModelError: τ not finite (or beyond that bound) at a row.
    """
    count = threads()
    pool = pin.ModelPool(robot.model, count)
    summary = Summary(robot)
    mask = np.isin(robot.names, list(measured))
    if mask.any():
        summary.comparison = Comparison(robot, mask)
    summary.body = body
    source = source or RunSource()
    done = 0
    for chunk in chunks:
        check_inputs(robot, chunk, done, mask, source)
        with np.errstate(all="ignore"):  # absurd values overflow: refused just below
            tau, rigid, extra = _torques(robot, chunk, friction, body, count, pool)
        check_torques(robot, chunk, tau, extra, done, source)
        done += len(chunk.t)
        if write is not None:
            write(chunk.t, tau, chunk.tau, extra)
        with np.errstate(all="ignore"):
            summary.add(chunk.t, chunk.q, chunk.qd, tau)
        if summary.comparison is not None:
            assert chunk.tau is not None  # a run with measured joints has them in every chunk
            summary.comparison.add(chunk.t, chunk.qd, tau, rigid, chunk.tau)
        if series is not None:
            series.add(chunk.t, chunk.qd, tau, chunk.tau)
        if progress is not None:
            progress(len(chunk.t))
    return summary


def _torques(robot: RobotModel, chunk: Chunk, friction: bool, body: FloatingRun | None,
             count: int, pool: pin.ModelPool) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """A chunk's τ, its rigid-body part, and a floating robot's per-row columns."""
    extra = None
    if body is not None:
        rigid, extra = body.add(chunk, count, pool)
    else:
        rigid = inverse_dynamics_batch(robot, chunk.q, chunk.qd, chunk.qdd,
                                       friction=False, threads=count, pool=pool)
    tau = rigid + friction_torques(robot, chunk.qd) if friction else rigid
    return tau, rigid, extra


def describe_run(result: Result, run: Run, friction: bool) -> None:
    """Say in a trajectory's result what was read, derived and compared, and how (before
    the notes the summary already has)."""
    said: list[str] = []
    if run.kind != "table":
        result.info["source"] = run.kind
    if run.derived:
        result.info["derived"] = list(run.derived)
        result.info["derivatives"] = run.derivation.record()
        said.append(f"derived from q(t) by {run.derivation.describe()}: "
                    f"{', '.join(run.derived)}")
        if (run.derivation.method == "gradient" and run.kind != "table"
                and not run.derivation.choice):
            said.append("plain differences amplify the noise of recorded positions; "
                        "--smooth WINDOW fits them instead")
    said += run.notes
    if run.ignored:
        shown = ", ".join(run.ignored[:8]) + (" …" if len(run.ignored) > 8 else "")
        said.append(f"columns of a simulate run, read but not inputs of τ: {shown}")
    if run.measured:
        result.info["measured"] = list(run.measured)
        unmeasured = [name for name in result.joints if name not in run.measured]
        if unmeasured:
            said.append(f"no measured torque for {', '.join(unmeasured)}: not compared")
        source = "the JointState efforts" if run.kind != "table" else "the tau_<joint> columns"
        model = "rigid-body τ + URDF friction" if friction else "rigid-body τ (no friction)"
        said.append(f"τ_meas: {source}; residual = τ_meas − τ_model ({model}); explained = "
                    "1 − ‖τ_meas − τ_model‖² / ‖τ_meas − mean(τ_meas)‖²")
        said.append("friction fit: b·q̇ + c·sign(q̇) by least squares on τ_meas − τ_rigid "
                    "(the URDF's friction left out), over samples faster than 0.01 rad/s "
                    "(0.001 m/s); standard errors by automated blocking (Jonsson 2018) for "
                    "correlated residuals; use b, c as <dynamics damping=\"b\" "
                    "friction=\"c\"/> or damping, friction in --rotors")
    result.notes[:0] = said
