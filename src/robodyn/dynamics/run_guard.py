"""A run's rows refused where their values would overflow the statistics of τ(t).

Squares of the torques, residuals and friction moments are summed over a run; a value
of 1e160 overflows them (numpy warns, the sums turn inf and the table contradicts
itself). No joint value, velocity, acceleration or torque is near `MAX_MAGNITUDE` in SI,
and below it a square is at most 1e200, so sums over any run robodyn reads stay finite.
The error names the run, the row or sample, its time, the joint and the value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robodyn.errors import InputError, ModelError
from robodyn.model import RobotModel
from robodyn.runs.window_choice import MAX_MAGNITUDE
from robodyn.runs.windows import Chunk

_QUANTITIES = (("q", "position"), ("qd", "velocity"), ("qdd", "acceleration"),
               ("tau", "measured torque"))


@dataclass(frozen=True)
class RunSource:
    """Where a run's rows come from, for errors.

    Attributes:
        path: the run's file ("-" for stdin).
        sample: what a row is called ("data row" in a table, "sample" of joint states).
        derived: the columns computed from q(t) ("qd_elbow", …).
    """

    path: str = "the trajectory"
    sample: str = "sample"
    derived: tuple[str, ...] = ()


def check_inputs(robot: RobotModel, chunk: Chunk, first: int, measured: np.ndarray,
                 source: RunSource) -> None:
    """Refuse a chunk whose q, q̇, q̈ or measured τ is not finite or beyond MAX_MAGNITUDE.

    Args:
        robot: the model (its joint names).
        chunk: the rows, SI.
        first: the number of rows before this chunk.
        measured: per joint, whether `chunk.tau` holds its measured torque.
        source: the run, for the message.

    Raises:
        InputError: naming the run, the row, its time, the joint, the column and value.
    """
    for quantity, what in _QUANTITIES:
        values = getattr(chunk, quantity)
        if values is None:
            continue
        bad = ~(np.abs(values) <= MAX_MAGNITUDE)
        if quantity == "tau":
            bad &= measured
        if bad.any():
            row, joint = map(int, np.argwhere(bad)[0])
            column = f"{quantity}_{robot.names[joint]}"
            derived = column in source.derived
            raise InputError(
                f"{_where(source, first, row, chunk)}, joint '{robot.names[joint]}': "
                f"{what} {column}{' (derived from q(t))' if derived else ''} = "
                f"{values[row, joint]:g} is "
                + ("not finite" if not np.isfinite(values[row, joint]) else
                   f"beyond ±{MAX_MAGNITUDE:g} SI"),
                "rows this close in time make derivatives overflow: check t and its unit"
                if derived else "is the row corrupt, or its unit wrong?")


def check_torques(robot: RobotModel, chunk: Chunk, tau: np.ndarray,
                  extra: np.ndarray | None, first: int, source: RunSource) -> None:
    """Refuse τ (or a floating base's wrench, `extra`) that is not finite or beyond
    MAX_MAGNITUDE: a model error naming the run's row, time and joint, and the URDF.

    Raises:
        ModelError: the first such value.
    """
    bad = ~(np.abs(tau) <= MAX_MAGNITUDE)
    if bad.any():
        row, joint = map(int, np.argwhere(bad)[0])
        name = robot.names[joint]
        raise ModelError(
            f"{_where(source, first, row, chunk)}, joint '{name}': τ = {tau[row, joint]:g} "
            f"(q = {chunk.q[row, joint]:g}, q̇ = {chunk.qd[row, joint]:g}, "
            f"q̈ = {chunk.qdd[row, joint]:g}) with {robot.description.path}: the run's "
            "values or the model's numbers overflow")
    if extra is not None and not (np.abs(extra) <= MAX_MAGNITUDE).all():
        row = int(np.argmax(~(np.abs(extra) <= MAX_MAGNITUDE).all(axis=1)))
        raise ModelError(f"{_where(source, first, row, chunk)}: the base's wrench or the "
                         f"contact forces are not finite with {robot.description.path}: "
                         "the run's values or the model's numbers overflow")


def _where(source: RunSource, first: int, row: int, chunk: Chunk) -> str:
    return f"{source.path}: {source.sample} {first + row + 1} (t = {chunk.t[row]:g} s)"
