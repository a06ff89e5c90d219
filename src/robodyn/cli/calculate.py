"""The static calculations, gravity and wrench, and what every calculation command
shares: loading the robot, the state, rendering (`motion.py` has inverse and forward)."""

from __future__ import annotations

from typing import Any

import click

from robodyn.cli import cli
from robodyn.cli.options import (
    CALCULATION_FORMATS,
    body_options,
    command_options,
    contact_texts,
    load_options,
    output_options,
    robot_argument,
    state_option,
    state_options,
    wrench_options,
)
from robodyn.cli.output import emit, resolve_format, tell, warn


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


def posture(robot: Any, options: dict[str, Any], name: str = "q") -> tuple[Any, Any]:
    """--q (simulate's --q0: `name`) and --base-pose, over an SRDF --stance when one is
    given."""
    q, pose, flag = options.get(name), options.get("base_pose"), f"--{name}"
    if options.get("stance") and not options.get("srdf"):
        raise click.UsageError("--stance needs --srdf FILE")
    if not options.get("srdf"):
        if q is None:
            raise click.UsageError(f"{flag} is required")
        return q, pose
    from robodyn.description.stance import read_stance
    from robodyn.values.vectors import parse_items

    stance = read_stance(options["srdf"], options.get("stance"))
    values = {joint: value for joint, value in stance.joints.items() if joint in robot.joints}
    ignored = sorted(set(stance.joints) - set(robot.joints))
    if ignored:
        warn(f"stance '{stance.name}': {len(ignored)} joints are not the robot's own and are "
             f"ignored ({', '.join(ignored[:6])}{' …' if len(ignored) > 6 else ''})")
    if q is not None:
        items = parse_items(q, flag)
        if all(item.name for item in items):
            given = robot.values(q, "q", flag)
            for item in items:
                values[str(item.name)] = float(given[robot.joints.index(item.name)])
        else:
            values = robot.values(q, "q", flag)  # positional: the stance is replaced
    if pose is None and stance.base is not None and robot.model.floating:
        pose = stance.base
    return values, pose


def body_arguments(options: dict[str, Any], *names: str) -> dict[str, Any]:
    """The floating-base and contact arguments of the API call, from the options."""
    arguments = {"base_pose": options.get("base_pose")}
    for name in names:
        if name == "contacts":
            arguments["contacts"] = contact_texts(options) or None
        elif name == "friction_coefficient":
            arguments[name] = options.get(name, 0.5)
        else:
            arguments[name] = options.get(name)
    return arguments


def inputs_of(options: dict[str, Any]) -> list[str]:
    """The files a command reads, which its output must never replace."""
    import os
    from pathlib import Path

    from robodyn.description.samples import resolve_robot

    files = [options[name] for name in ("rotors", "trajectory", "state", "srdf")
             if options.get(name) and options[name] != "-"]
    run = options.get("trajectory")
    if run and os.path.isdir(run):  # a rosbag2 folder: never write over what is in it
        files += [str(p) for p in Path(run).iterdir() if p.is_file()]
    if options.get("robot"):
        files.append(str(resolve_robot(options["robot"])[0]))
    return files + list(options.get("_files", ()))


def render(result: Any, options: dict[str, Any]) -> None:
    """Warnings to stderr, the result to stdout or --output in the format asked."""
    from robodyn.files import check_output
    from robodyn.render import calculation_renderer

    if options["output"] not in (None, "-"):
        check_output(options["output"], inputs_of(options))  # an input: the first to say
    fmt = resolve_format(options["fmt"], options["output"], CALCULATION_FORMATS, "table")
    for message in result.warnings:
        warn(message)
    text = calculation_renderer(fmt, options["output"])(result)
    emit(text, options["output"], inputs_of(options))


def wrench_arguments(options: dict[str, Any]) -> dict[str, Any]:
    return {"frame": options.get("frame"), "force": options.get("force"),
            "moment": options.get("moment"),
            "reference": options.get("reference") or "local-world-aligned"}


def require(options: dict[str, Any], *names: str) -> None:
    for name in names:
        if options.get(name) is None:
            raise click.UsageError(f"--{name} is required")


def refuse_a_terminal(what: str) -> None:
    """Reading stdin from a terminal would wait for typing: a usage error instead."""
    import sys

    if sys.stdin.isatty():
        raise click.UsageError(f"{what} reads standard input, which is a terminal: pipe joint "
                               "states in (ros2 topic echo --once /joint_states | robodyn …)")


def seconds(stamp: int) -> str:
    """A stamp [ns] as seconds with every digit: 1700000000.000000005."""
    return f"{stamp // 1_000_000_000}.{stamp % 1_000_000_000:09d}"


def joint_state(options: dict[str, Any], robot: Any, uses: tuple[str, ...]) -> dict[str, Any]:
    """The vectors a command takes, from its options and from --state if given.

    --state gives q (position), and where the command uses them q̇ (velocity) and the
    effort ("measured" τ, or "tau" to apply); an explicit --qd or --tau wins over the
    state's, and --q with --state is a usage error.
    """
    values = {name: options.get(name) for name in ("q", "qd", "qdd", "tau", "base_pose")}
    if not options.get("state"):
        if "srdf" in options:  # the commands that take an SRDF stance
            values["q"], values["base_pose"] = posture(robot, options)
        require(values, "q")
        return values
    for name in ("q", "srdf", "stance"):
        if options.get(name):
            raise click.UsageError(f"--{name} and --state both give q: use one")
    if options["state"] == "-":
        refuse_a_terminal("--state -")
    state = robot.read_state(options["state"])
    values["q"] = state.q
    notes = []
    if "qd" in uses:
        if values["qd"] is None and state.qd is not None:
            values["qd"] = state.qd
        elif values["qd"] is None:
            notes.append("the joint state has no velocity: q̇ = 0")
    if "measured" in uses and state.tau is not None:
        values["measured"] = state.tau
    if "tau" in uses and values["tau"] is None:
        if state.tau is None:
            raise click.UsageError("the joint state has no effort: give --tau")
        values["tau"] = state.tau
    if "qdd" in uses and values["qdd"] is None:
        notes.append("a joint state has no acceleration: q̈ = 0 (give --qdd)")
    stamp = "" if state.stamp is None else f" (stamp {seconds(state.stamp)} s)"
    values["notes"] = [f"state from {state.source}{stamp}", *notes]
    return values


@cli.command()
@robot_argument()
@state_options("q")
@state_option
@load_options
@wrench_options(frame_required=False)
@body_options()
@output_options
@command_options
def gravity(options: dict[str, Any]) -> None:
    """Holding torques g(q) of a pose; with --payload, with and without it.

    With --state, q comes from a joint state, and its effort (a robot at rest) is shown
    beside g(q) with the residual.

    \b
    Examples:
      robodyn gravity ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --payload "5 kg"
      ros2 topic echo --once /joint_states | robodyn gravity my_robot.urdf --state -

    A legged robot standing on its feet: --base floating --contact FOOT… (one per foot;
    FRAME:6d for a flat sole); the contact forces and the torques that hold it.
    """
    robot = load_robot(options)
    values = joint_state(options, robot, ("measured",))
    result = robot.gravity(values["q"], **wrench_arguments(options),
                           measured=values.get("measured"),
                           **{**body_arguments(options, "contacts", "friction_coefficient"),
                              "base_pose": values["base_pose"]})
    result.notes += values.get("notes", [])
    render(result, options)


@cli.command()
@robot_argument()
@state_options("q")
@state_option
@wrench_options(frame_required=True)
@load_options
@output_options
@command_options
def wrench(options: dict[str, Any]) -> None:
    """Joint torques τ = Jᵀ F that balance a wrench the robot exerts at a frame.

    F is the wrench the robot exerts on its environment (pushing down on a table is a
    force along -z in world axes); the output names the reference used. With --payload,
    τ also carries the payload's weight (the robot's own weight is left out: see gravity).

    With --state, q comes from a joint state.

    \b
    Examples:
      robodyn wrench ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --frame tool0 --force "0 0 -50"
      echo '{"pivot": 0.5}' | robodyn wrench pendulum --state - --frame bob --force "1 0 0"
    """
    if options["force"] is None and options["moment"] is None:
        raise click.UsageError("give --force and/or --moment")
    if not options["state"]:
        require(options, "q")
    robot = load_robot(options)
    values = joint_state(options, robot, ())
    result = robot.wrench(values["q"], **wrench_arguments(options))
    result.notes += values.get("notes", [])
    render(result, options)
