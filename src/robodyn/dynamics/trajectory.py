"""Inverse dynamics over a trajectory: τ(t) chunk by chunk, and its summary.

The summary gives, per joint, the peak and RMS torque, the peak speed and power, each
against the URDF's effort and velocity limits; exceeded limits are warnings.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from robodyn.dynamics.batch import inverse_dynamics_batch
from robodyn.dynamics.series import Series
from robodyn.inputs import units
from robodyn.model import RobotModel
from robodyn.results import Result, column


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
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = self.peak / self.effort
        result = Result("inverse", self.robot.description.name, self.robot.names, [
            column("peak_tau", "peak |τ|", self.peak, torque),
            column("peak_tau_time", "at t", self.peak_time, [units.TIME] * n),
            column("rms_tau", "RMS τ", np.sqrt(self.squares / max(self.count, 1)), torque),
            column("effort_limit", "limit", self.effort, torque),
            column("peak_effort_ratio", "peak/limit", ratio, [units.NUMBER] * n),
            column("peak_qd", "peak |q̇|", self.peak_speed, speed),
            column("velocity_limit", "q̇ limit", self.velocity, speed),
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
        return result


def threads() -> int:
    """Worker threads for batches: the machine's cores, at most 8."""
    return max(1, min(os.cpu_count() or 1, 8))


def run_trajectory(robot: RobotModel, chunks: Iterable[Any], friction: bool,
                   write: Callable[[np.ndarray, np.ndarray], None] | None = None,
                   progress: Callable[[int], None] | None = None,
                   series: Series | None = None) -> Summary:
    """τ(t) of every chunk of states (Pinocchio's rneaInParallel), written and summarised.

    Args:
        robot: the model.
        chunks: an iterable of `io.trajectory.Chunk`.
        friction: whether the URDF friction applies.
        write: called with (t, τ) per chunk, or None.
        progress: called with the number of rows done per chunk, or None.
        series: a `Series` that also keeps τ(t), q̇(t) and power for plots, or None.
    """
    import pinocchio as pin

    count = threads()
    pool = pin.ModelPool(robot.model, count)
    summary = Summary(robot)
    for chunk in chunks:
        tau = inverse_dynamics_batch(robot, chunk.q, chunk.qd, chunk.qdd, friction=friction,
                                     threads=count, pool=pool)
        if not np.isfinite(tau).all():
            raise_nonfinite(robot)
        if write is not None:
            write(chunk.t, tau)
        summary.add(chunk.t, chunk.q, chunk.qd, tau)
        if series is not None:
            series.add(chunk.t, chunk.qd, tau)
        if progress is not None:
            progress(len(chunk.t))
    return summary


def raise_nonfinite(robot: RobotModel) -> None:
    """τ(t) overflowed: a model error, never a NaN in a file."""
    from robodyn.errors import ModelError

    raise ModelError(f"{robot.description.path}: τ(t) is not finite: the trajectory's "
                     "values or the model's numbers overflow")
