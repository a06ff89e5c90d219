"""Inverse dynamics over a recorded or planned run: τ(t) streamed out, and its summary.

The run is a CSV or Parquet table, a bag of joint states, or joint states on stdin
(`runs/open.py` opens each); `dynamics/trajectory.py` computes τ chunk by chunk.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING

from robodyn.calc.floating import contact_list
from robodyn.dynamics.floating_run import FloatingRun
from robodyn.dynamics.run_guard import RunSource
from robodyn.dynamics.series import Series
from robodyn.dynamics.trajectory import describe_run, run_trajectory
from robodyn.errors import InputError
from robodyn.results import Result
from robodyn.runs.background import WriteBehind, read_ahead
from robodyn.runs.open import (
    RunOptions,
    hold_values,
    lock_values,
    open_run,
    parse_smooth,
    run_units,
)
from robodyn.runs.torque_writer import TorqueWriter

if TYPE_CHECKING:
    from robodyn.calc.robot_like import RobotLike
    from robodyn.values.coerce import Value


def inverse_over_run(robot: RobotLike, path: str, *, output: str | None = None,
                     inputs: tuple[str, ...] | list[str] = (),
                     on_progress: Callable[[int, int], None] | None = None,
                     topic: str | None = None, time_source: str = "auto",
                     units: str | Mapping[str, str] | None = None,
                     smooth: str | float | None = "auto", series: int = 0,
                     contacts: list[str] | None = None,
                     friction_coefficient: float = 0.5, hold: Value | None = None,
                     lock: Mapping[str, Value | None] | None = None) -> Result:
    """τ(t) of every sample of a run and its summary (see `Robot.inverse_trajectory`)."""
    if isinstance(series, bool) or not isinstance(series, numbers.Integral) or series < 0:
        raise InputError(f"series: expected a whole number of points, 0 or more, got "
                         f"{series!r}", "0 keeps no series; 1000 is about a plot's width")
    defaults = run_units(units)
    run = open_run(path, robot.model,
                   RunOptions(topic, time_source, defaults, parse_smooth(smooth),
                              hold_values(robot.model, hold),
                              lock_values(robot.model, lock or {})))
    done = [0]

    def progress(rows: int) -> None:
        done[0] += rows
        if on_progress is not None:
            on_progress(done[0], run.rows)

    friction = robot.loads.friction
    kept = None
    if series > 0 or run.measured:
        kept = Series(robot.joints, series or 1000, measured=bool(run.measured))
    body = None
    if robot.model.floating:
        body = FloatingRun(robot.model, contact_list(robot.model, contacts),
                         friction_coefficient)
    elif contacts:
        contact_list(robot.model, contacts)  # refused: a fixed base needs no contacts
    chunks = read_ahead(run.chunks)  # the next chunk is read while this one is computed
    source = RunSource(path, "data row" if run.kind == "table" else "sample", run.derived)
    if output is None:
        summary = run_trajectory(robot.model, chunks, friction, None, progress,
                                 run.measured, kept, body, source)
    else:
        protected = [path, robot.model.description.path, *inputs]
        extra = body.columns if body is not None else []
        with TorqueWriter(output, robot.joints, protected, run.measured, extra) as writer, \
                WriteBehind(writer.write) as behind:  # …and the last one written
            summary = run_trajectory(robot.model, chunks, friction, behind.put,
                                     progress, run.measured, kept, body, source)
    result = summary.result()
    result.inputs = robot.inputs()
    result.inputs["trajectory"] = path
    if body is not None:
        if contacts:  # after the inputs record is made, which would replace it
            result.inputs["contacts"] = [c.text for c in body.contacts]
        if not run.base:
            result.notes.append("no base_ columns: the base is held at the origin, at rest")
    result.series = kept
    result.info["torques"] = output
    if run.held:
        result.info["held"] = dict(run.held)
    describe_run(result, run, friction)
    if output is not None and output != "-":
        result.notes.append(f"τ(t) written to {output}"
                            + (" (with tau_measured_<joint>)" if run.measured else ""))
    return result
