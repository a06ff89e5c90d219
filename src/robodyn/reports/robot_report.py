"""A robot's report: the check's findings and measured numbers, the model, a trajectory.

`report(...)` (also `robodyn.report`) checks one robot with everything a report shows
collected (`CheckOptions.collect`), optionally runs a trajectory through inverse
dynamics keeping τ(t), q̇(t) and power for plots (τ_meas beside τ_model when the run
has measured torques; q(t) beside its target when it is a simulate run with qref_
columns), and writes the report as HTML or Markdown (`reports`). `RobotReport`
(`record.py`) is what the renderers read; `check --format html|md` builds one per file
from its `FileResult`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any

import pinocchio as pin

from robodyn import __version__
from robodyn.calc.loading import load, make_payload
from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file_result
from robodyn.description.samples import resolve_robot
from robodyn.dynamics.series import Bands
from robodyn.files import input_status, path_text
from robodyn.findings import FileResult
from robodyn.model import Payload
from robodyn.reports import write_report
from robodyn.reports.record import RobotReport
from robodyn.runs.run_targets import find_targets, read_targets
from robodyn.values import units
from robodyn.values.coerce import Value, as_vector

if TYPE_CHECKING:
    from robodyn.calc.robot import Robot
    from robodyn.model import RobotModel

SERIES_POINTS = 1000  # buckets of a trajectory's τ(t), q̇(t) and power kept for plots


def versions() -> dict[str, str]:
    """robodyn's and Pinocchio's versions."""
    return {"robodyn": __version__, "pinocchio": pin.__version__}


def describe_settings(result: FileResult, options: CheckOptions,
                      config: str | None = None) -> list[tuple[str, str]]:
    """The inputs and settings of a check, as (name, value) pairs for people."""
    description = result.description
    rows = [("URDF", result.path)]
    if description is not None:
        rows += [("robot", description.name), ("SHA-256", description.sha256)]
    gravity = " ".join(f"{v:g}" for v in options.gravity)
    rows += [("gravity", f"{gravity} m/s²"), ("payload", _payload_text(result, options)),
             ("sampled poses", f"{options.samples} (seed {options.seed}, uniform within the "
                               "joint limits)"),
             ("energy-drift run", f"{options.integrator}, dt {options.dt:g} s, "
                                  f"{options.duration:g} s from rest, tolerance "
                                  f"{options.drift_limit:g}"),
             ("condition limit", f"{options.condition_limit:g}")]
    if options.base != "fixed":
        rows.append(("base", f"{options.base} (the whole body, nothing welded)"))
    if options.contacts:
        rows.append(("contacts", f"{', '.join(options.contacts)} (friction coefficient "
                                 f"{options.friction_coefficient:g})"))
    if options.lock:
        rows.append(("locked in the simulation", ", ".join(options.lock)))
    if options.select:
        rows.append(("rules selected", ", ".join(sorted(options.select))))
    if options.ignore:
        rows.append(("rules ignored", ", ".join(sorted(options.ignore))))
    xacro_args = options.sources.xacro_args
    if xacro_args:
        rows.append(("xacro arguments", " ".join(f"{k}:={v}" for k, v in xacro_args.items())))
    rows.append(("configuration", config or "none"))
    return rows


def _payload_text(result: FileResult, options: CheckOptions) -> str:
    payload = options.payload
    if payload is None:
        return "none"
    frame = result.evidence.get("payload", {}).get("frame") or payload.frame or "(default)"
    com = " ".join(f"{v:g}" for v in payload.com)
    return f"{payload.mass:g} kg at {frame}, CoM {com} m"


def report(robot: str, output: str | None = None, *, trajectory: str | None = None,
           payload: str | float | Payload | None = None, payload_frame: str | None = None,
           payload_com: Value | None = None, payload_inertia: Value | None = None,
           gravity: Value | None = None,
           rotors: str | None = None, friction: bool = True, fail_on: str = "never",
           command: str | None = None, config: str | None = None,
           protected: tuple[str, ...] = (), timestamp: bool = False,
           on_progress: Callable[[int, int], None] | None = None,
           topic: str | None = None, time_source: str = "auto",
           **settings: Any) -> RobotReport:
    """Check one robot and make its report; write it to `output` (.html or .md).

    Args:
        robot: a .urdf path or a bundled robot's name.
        output: the report file: .html (one self-contained page) or .md (with its plots
            as SVG files in a folder beside it); None writes nothing.
        trajectory: a CSV or Parquet trajectory to run through inverse dynamics.
        payload: its mass ("5 kg", or kg), or a `model.Payload`; None for none.
        payload_frame, payload_com, payload_inertia: where it is (default: the robot's
            one end effector), its centre of mass [m] and inertia [kg·m²], as for `load`.
        gravity: [m/s²] (default 0 0 −9.81).
        rotors: a TOML side file of rotor inertia (shown per joint, used for τ(t)).
        friction: whether τ(t) includes the URDF's <dynamics> friction.
        fail_on: the severity at which `exit_code` is 1.
        command: the command line to record (default: this call, in Python).
        config: the configuration file the settings came from, to record.
        protected: files the output must never replace (the inputs are added).
        timestamp: record when the report was made (off: the same inputs give the same
            bytes, so reports can be committed and diffed).
        on_progress: called with (stages done, stages in all): the check, the
            trajectory, the page written.
        topic: a bag's JointState topic (default: its only one).
        time_source: how a bag's or stream's samples are timed: "auto" (header stamps,
            or receive times when all are 0), "header" or "receive".
        settings: `CheckOptions` fields (samples, seed, integrator, …), each of its own
            type (hence `Any`).

    Raises:
        InputError: a robot, trajectory or rotor file that cannot be opened, or a
            payload that cannot be placed (a robot with several end effectors needs its
            frame). A URDF that opens but does not parse is reported (its findings).
    """
    robot = path_text(robot)
    output, trajectory, rotors = path_text(output), path_text(trajectory), path_text(rotors)
    if payload is not None and not isinstance(payload, Payload):
        payload = make_payload(payload, payload_frame, payload_com, payload_inertia)
    if gravity is not None:
        settings["gravity"] = tuple(as_vector(gravity, units.ACCELERATION, "gravity", 3))
    options = replace(CheckOptions(**settings), payload=payload, collect=True)
    path = str(resolve_robot(robot)[0])
    input_status(path, "URDF")  # a mistyped path is an error, not a report of one finding
    loaded = _loaded(robot, options, rotors, friction) if (
        trajectory or rotors or options.payload) else None
    stages = 1 + (2 if trajectory and loaded is not None else 0) + (output is not None)
    advance = _stages(on_progress, stages)
    result = check_file_result(robot, options)
    advance()
    made = RobotReport(result, options, fail_on, command or _python_call(robot, output),
                       describe_settings(result, options, config), versions())
    if loaded is not None:
        made.armature = dict(loaded.loads.armature)
        if rotors:
            made.settings.append(("rotors", rotors))
    if trajectory and loaded is not None:
        made.trajectory = loaded.inverse_trajectory(
            trajectory, series=SERIES_POINTS, contacts=list(options.contacts) or None,
            friction_coefficient=options.friction_coefficient, topic=topic,
            time_source=time_source)
        advance()
        made.targets = run_targets(trajectory, loaded.model)
        advance()
        made.settings += [("trajectory", trajectory),
                          *([("topic", topic)] if topic else []),
                          *([("time source", time_source)] if time_source != "auto" else []),
                          ("friction in τ(t)", "URDF <dynamics>" if friction else "off")]
    if timestamp:
        made.settings.append(("made", datetime.now(UTC).isoformat(timespec="seconds")))
    if output is not None:
        inputs = [path, *(f for f in (trajectory, rotors, config) if f), *protected]
        write_report(made, output, inputs)
        advance()
    return made


def _stages(on_progress: Callable[[int, int], None] | None, total: int
            ) -> Callable[[], None]:
    """A callback marking one more of `total` stages done (nothing without on_progress)."""
    done = [0]

    def advance() -> None:
        done[0] += 1
        if on_progress is not None:
            on_progress(done[0], total)

    return advance


def _loaded(robot: str, options: CheckOptions, rotors: str | None, friction: bool) -> Robot:
    """The API's robot with the report's loads (a payload that cannot be placed, or an
    unknown rotor joint, is an input error here rather than a finding)."""
    payload = options.payload
    inertia = None
    if payload is not None:
        (ixx, ixy, ixz), (_, iyy, iyz), (_, _, izz) = payload.inertia
        inertia = [ixx, iyy, izz, ixy, ixz, iyz]
    return load(robot, gravity=list(options.gravity),
                payload=None if payload is None else payload.mass,
                payload_frame=None if payload is None else payload.frame,
                payload_com=None if payload is None else list(payload.com),
                payload_inertia=inertia, rotors=rotors, friction=friction,
                base=options.base, xacro_args=options.sources.xacro_args,
                package_paths=options.sources.package_paths)


def run_targets(path: str, robot: RobotModel, points: int = SERIES_POINTS) -> Bands | None:
    """q(t) [rad] or [m] and its target qref(t) of a run file with qref_ columns (what
    `robodyn simulate -o` writes), as min/max bands of about `points` buckets; None for
    a run without them."""
    targets = find_targets(path, robot)
    if targets is None:
        return None
    bands = Bands(robot.names, points, ("q", "qref"))
    for t, q, qref in read_targets(targets):
        bands.fold(t, [q, qref])
    return bands


def _python_call(robot: str, output: str | None) -> str:
    return f"robodyn.report({robot!r}" + ("" if output is None else f", {output!r}") + ")"


def from_check(result: FileResult, options: CheckOptions, fail_on: str, command: str,
               config: str | None = None) -> RobotReport:
    """The report of one file of a `check --format html|md` run."""
    return RobotReport(result, options, fail_on, command,
                       describe_settings(result, options, config), versions())
