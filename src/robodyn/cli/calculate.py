"""The calculation commands: inverse, forward, gravity, wrench."""

from __future__ import annotations

import sys
from typing import Any

import click

from robodyn.cli import cli
from robodyn.cli.options import (
    CALCULATION_FORMATS,
    body_options,
    command_options,
    load_options,
    output_options,
    robot_argument,
    state_options,
    wrench_options,
)
from robodyn.cli.output import emit, progress_bar, resolve_format, tell, warn


def load_robot(options: dict[str, Any]) -> Any:
    """The API's Robot for ROBOT and the load options; its notes go to stderr."""
    from robodyn.api import load

    if (options.get("payload_frame") or options.get("payload_com")
            or options.get("payload_inertia")) and not options.get("payload"):
        raise click.UsageError("--payload-frame, --payload-com and --payload-inertia need "
                               "--payload MASS")
    robot = load(options["robot"], gravity=options.get("gravity"),
                 payload=options.get("payload"), payload_frame=options.get("payload_frame"),
                 payload_com=options.get("payload_com"),
                 payload_inertia=options.get("payload_inertia"), rotors=options.get("rotors"),
                 friction=not options.get("no_friction", False),
                 base=options.get("base") or "fixed", xacro_args=options.get("xacro_args"),
                 package_paths=options.get("package_paths"))
    options["_files"] = robot.model.description.files
    tell(robot.notes)
    return robot


def posture(robot: Any, options: dict[str, Any]) -> tuple[Any, Any]:
    """--q and --base-pose, over an SRDF --stance when one is given."""
    from robodyn.inputs.stance import read_stance
    from robodyn.inputs.vectors import parse_items

    q, pose = options.get("q"), options.get("base_pose")
    if options.get("stance") and not options.get("srdf"):
        raise click.UsageError("--stance needs --srdf FILE")
    if not options.get("srdf"):
        if q is None:
            raise click.UsageError("--q is required")
        return q, pose
    stance = read_stance(options["srdf"], options.get("stance"))
    values = {name: value for name, value in stance.joints.items() if name in robot.joints}
    ignored = sorted(set(stance.joints) - set(robot.joints))
    if ignored:
        warn(f"stance '{stance.name}': {len(ignored)} joints are not the robot's own and are "
             f"ignored ({', '.join(ignored[:6])}{' …' if len(ignored) > 6 else ''})")
    if q is not None:
        items = parse_items(q, "--q")
        if all(item.name for item in items):
            given = robot.values(q, "q", "--q")
            for item in items:
                values[str(item.name)] = float(given[robot.joints.index(item.name)])
        else:
            values = robot.values(q, "q", "--q")  # positional: the stance is replaced
    if pose is None and stance.base is not None and robot.model.floating:
        pose = stance.base
    return values, pose


def _body(options: dict[str, Any], *names: str) -> dict[str, Any]:
    """The floating-base and contact arguments of the API call, from the options."""
    arguments = {"base_pose": options.get("base_pose")}
    for name in names:
        if name == "contacts":
            arguments["contacts"] = list(options.get("contacts") or ()) or None
        elif name == "friction_coefficient":
            arguments[name] = options.get(name, 0.5)
        else:
            arguments[name] = options.get(name)
    return arguments


def inputs_of(options: dict[str, Any]) -> list[str]:
    """The files a command reads, which its output must never replace."""
    from robodyn.io.samples import resolve_robot

    files = [options[name] for name in ("rotors", "trajectory") if options.get(name)]
    if options.get("robot"):
        files.append(str(resolve_robot(options["robot"])[0]))
    return files + list(options.get("_files", ()))


def render(result: Any, options: dict[str, Any]) -> None:
    """Warnings to stderr, the result to stdout or --output in the format asked."""
    from robodyn.render import calculation_renderer

    fmt = resolve_format(options["fmt"], options["output"], CALCULATION_FORMATS, "table")
    for message in result.warnings:
        warn(message)
    emit(calculation_renderer(fmt)(result), options["output"], inputs_of(options))


def _wrench_arguments(options: dict[str, Any]) -> dict[str, Any]:
    return {"frame": options.get("frame"), "force": options.get("force"),
            "moment": options.get("moment"),
            "reference": options.get("reference") or "local-world-aligned"}


def _require(options: dict[str, Any], *names: str) -> None:
    for name in names:
        if options.get(name) is None:
            raise click.UsageError(f"--{name} is required")


@cli.command()
@robot_argument()
@state_options("q", "qd", "qdd")
@load_options
@wrench_options(frame_required=False)
@click.option("--terms", is_flag=True, help="Show each term: M q̈, C q̇, g, Jᵀ F_ext, τ_f.")
@click.option("--matrices", is_flag=True, help="Also print M(q) and C(q, q̇).")
@click.option("--trajectory", type=click.Path(dir_okay=False), metavar="FILE",
              help="CSV or Parquet of t, q_<joint> [, qd_<joint>, qdd_<joint>].")
@click.option("--summary", type=click.Path(dir_okay=False, allow_dash=True), metavar="FILE",
              help="With --trajectory: write the summary to FILE (format from its suffix).")
@click.option("--fail-on-limits", is_flag=True,
              help="With --trajectory: exit 1 when a torque or speed exceeds its URDF limit.")
@body_options(twist=True, acceleration=True)
@output_options
@command_options
def inverse(options: dict[str, Any]) -> None:
    """Joint torques τ that a state (q, q̇, q̈) requires: inverse dynamics.

    With --trajectory, τ(t) for every row, written to --output (CSV or Parquet by its
    suffix; `-o -` is CSV on stdout), and a per-joint summary of peak and RMS torque,
    speed and power against the URDF limits, on stdout (or --summary FILE).

    \b
    Examples:
      robodyn inverse ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --qdd "1 1 1 0 0 0" --terms
      robodyn inverse two_link_arm --q "shoulder=30 deg" --payload "1 kg"
    """
    if options["trajectory"]:
        return _inverse_trajectory(options)
    for name in ("summary", "fail_on_limits"):
        if options[name]:
            raise click.UsageError(f"--{name.replace('_', '-')} goes with --trajectory")
    robot = load_robot(options)
    q, pose = posture(robot, options)
    result = robot.inverse(q, options["qd"], options["qdd"], **_wrench_arguments(options),
                           terms=options["terms"], matrices=options["matrices"],
                           **{**_body(options, "base_twist", "base_acc", "contacts",
                                      "friction_coefficient"), "base_pose": pose})
    render(result, options)


def _inverse_trajectory(options: dict[str, Any]) -> None:
    """inverse --trajectory: τ(t) to --output, the summary to stdout or --summary."""
    from robodyn.render import calculation_renderer

    clashing = [f"--{name}" for name in ("q", "qd", "qdd", "force", "moment", "frame",
                                         "base_pose", "base_twist", "base_acc", "srdf")
                if options[name]] + [f"--{n}" for n in ("terms", "matrices") if options[n]]
    clashing += ["--contact"] if options["contacts"] else []
    clashing += ["--base floating"] if options["base"] == "floating" else []
    if clashing:
        raise click.UsageError(f"{clashing[0]} does not go with --trajectory")
    output = options["output"]
    robot = load_robot(options)
    with progress_bar("inverse dynamics") as bar:
        summary = robot.inverse_trajectory(options["trajectory"], output=output,
                                           inputs=inputs_of(options), on_progress=bar)
    target = options["summary"]
    fmt = resolve_format(options["fmt"], target, CALCULATION_FORMATS, "table")
    for message in summary.warnings:
        warn(message)
    text = calculation_renderer(fmt)(summary)
    if target is None and output == "-":
        click.echo(text, nl=False, err=True)  # stdout carries τ(t)
    else:
        emit(text, target, inputs_of(options))
    if options["fail_on_limits"] and summary.info.get("limits_exceeded"):
        sys.exit(1)


@cli.command()
@robot_argument(required=False)
@state_options("q", "qd", "tau")
@load_options
@wrench_options(frame_required=False)
@click.option("--mass-matrix", metavar="\"M11 M12; M21 M22\"",
              help="Hand calculation without a URDF: M, rows separated by ';'.")
@click.option("--bias", metavar="VECTOR", help="With --mass-matrix: c = C(q, q̇) q̇.")
@click.option("--gravity-torque", metavar="VECTOR", help="With --mass-matrix: g(q).")
@click.option("--external-torque", metavar="VECTOR",
              help="With --mass-matrix: τ_ext = Jᵀ F_ext (default 0).")
@body_options(twist=True)
@output_options
@command_options
def forward(options: dict[str, Any]) -> None:
    """Joint accelerations q̈ that torques τ produce at (q, q̇): forward dynamics.

    Without ROBOT, solves M q̈ = τ − c − g − τ_ext for numbers given by hand.

    \b
    Examples:
      robodyn forward ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --tau "0 10 5 0 0 0"
      robodyn forward --mass-matrix "4 1; 1 2" --bias "0.5 -0.2" \\
          --gravity-torque "12 3" --tau "30 10"
    """
    if options["robot"] is None:
        return _forward_by_hand(options)
    if options["mass_matrix"] or options["bias"] or options["gravity_torque"] or options[
            "external_torque"]:
        raise click.UsageError("--mass-matrix, --bias, --gravity-torque and --external-torque "
                               "are for use without ROBOT")
    _require(options, "tau")
    robot = load_robot(options)
    q, pose = posture(robot, options)
    render(robot.forward(q, options["qd"], options["tau"], **_wrench_arguments(options),
                         **{**_body(options, "base_twist", "contacts"), "base_pose": pose}),
           options)


def _forward_by_hand(options: dict[str, Any]) -> None:
    """forward without ROBOT: the hand calculation."""
    from robodyn.api import forward_by_hand
    from robodyn.inputs.vectors import parse_matrix

    needed = ["mass_matrix", "bias", "gravity_torque", "tau"]
    missing = [f"--{n.replace('_', '-')}" for n in needed if options[n] is None]
    if missing:
        raise click.UsageError(f"give ROBOT, or {', '.join(missing)} for a hand calculation")
    result = forward_by_hand(parse_matrix(options["mass_matrix"], "--mass-matrix"),
                             options["bias"], options["gravity_torque"], options["tau"],
                             options["external_torque"])
    render(result, options)


@cli.command()
@robot_argument()
@state_options("q")
@load_options
@wrench_options(frame_required=False)
@body_options()
@output_options
@command_options
def gravity(options: dict[str, Any]) -> None:
    """Holding torques g(q) of a pose; with --payload, with and without it.

    \b
    Example:
      robodyn gravity ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --payload "5 kg"

    A legged robot standing on its feet: --base floating --contact FOOT… (one per foot;
    FRAME:6d for a flat sole); the contact forces and the torques that hold it.
    """
    robot = load_robot(options)
    q, pose = posture(robot, options)
    render(robot.gravity(q, **_wrench_arguments(options),
                         **{**_body(options, "contacts", "friction_coefficient"),
                            "base_pose": pose}), options)


@cli.command()
@robot_argument()
@state_options("q")
@wrench_options(frame_required=True)
@load_options
@output_options
@command_options
def wrench(options: dict[str, Any]) -> None:
    """Joint torques τ = Jᵀ F that balance a wrench the robot exerts at a frame.

    F is the wrench the robot exerts on its environment (pushing down on a table is a
    force along -z in world axes); the output names the reference used. With --payload,
    τ also carries the payload's weight (the robot's own weight is left out: see gravity).

    \b
    Example:
      robodyn wrench ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --frame tool0 --force "0 0 -50"
    """
    _require(options, "q")
    if options["force"] is None and options["moment"] is None:
        raise click.UsageError("give --force and/or --moment")
    robot = load_robot(options)
    render(robot.wrench(options["q"], **_wrench_arguments(options)), options)
