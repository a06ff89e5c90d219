"""The static calculations, gravity and wrench, and what every calculation command
shares: loading the robot, the state, rendering (`motion.py` has inverse and forward)."""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import click

from robodyn.api import load as load_api
from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    OutputOptions,
    SourceOptions,
    StanceOptions,
    StateOptions,
    WrenchOptions,
)
from robodyn.cli import cli
from robodyn.cli.options import (
    CALCULATION_FORMATS,
    body_options,
    load_options,
    output_options,
    robot_argument,
    state_option,
    state_options,
    wrench_options,
)
from robodyn.cli.output import emit, resolve_format, tell, warn
from robodyn.description.samples import resolve_robot
from robodyn.errors import OptionError
from robodyn.files import check_output
from robodyn.render import calculation_renderer

if TYPE_CHECKING:
    from robodyn.calc.posture import Posture
    from robodyn.calc.robot import Robot
    from robodyn.results import Result


def load_robot(robot: str, sources: SourceOptions, load: LoadOptions,
               base: BaseOptions | None = None) -> Robot:
    """The API's Robot for ROBOT and the load options; its notes go to stderr."""
    if load.payload_details_without_mass():
        raise click.UsageError("--payload-frame, --payload-com and --payload-inertia need "
                               "--payload MASS")
    loaded = load_api(robot, options=load, sources=sources,
                      base=(base.base if base else None) or "fixed")
    tell(loaded.notes)
    return loaded


@contextlib.contextmanager
def usage_errors() -> Iterator[None]:
    """The API's OptionError (a missing or clashing value) as click's usage error."""
    try:
        yield
    except OptionError as exc:
        raise click.UsageError(str(exc)) from None


def posture(robot: Robot, q: str | None, base: BaseOptions, stance: StanceOptions,
            flag: str = "--q", state: StateOptions | None = None) -> Posture:
    """--q (simulate's --q0: `flag`) and --base-pose, over an SRDF --stance when one is
    given, with `state`'s --qd, --qdd and --tau; the stance's joints the robot lacks are
    the posture's warnings, which the command puts first in its result's (`told`)."""
    with usage_errors():
        given = robot.posture(q, srdf=stance.srdf, stance=stance.stance, flag=flag,
                              base_pose=base.base_pose,
                              qd=None if state is None else state.qd,
                              qdd=None if state is None else state.qdd,
                              tau=None if state is None else state.tau)
    return given


def told(result: Result, given: Posture) -> Result:
    """`result` with the notes and warnings of where its state came from (a stance's
    joints the robot lacks), so stderr and every format carry them once."""
    result.notes += given.notes
    result.warnings[:0] = given.warnings
    return result


def inputs_of(robot: str | None, *files: str | None, loaded: Robot | None = None
              ) -> list[str]:
    """The files a command reads (ROBOT, --rotors, --trajectory, --state, --srdf… and
    the robot's own), which its output must never replace."""
    named = [name for name in files if name and name != "-"]
    found = list(named)
    for name in named:
        if os.path.isdir(name):  # a rosbag2 folder: never write over what is in it
            found += [str(p) for p in Path(name).iterdir() if p.is_file()]
    if robot:
        found.append(str(resolve_robot(robot)[0]))
    return found + (list(loaded.model.description.files) if loaded is not None else [])


def render(result: Result, output: OutputOptions, inputs: list[str]) -> None:
    """Warnings to stderr, the result to stdout or --output in the format asked."""
    if output.output not in (None, "-"):
        check_output(output.output, inputs)  # an input: the first thing to say
    fmt = resolve_format(output.fmt, output.output, CALCULATION_FORMATS, "table")
    for message in result.warnings:
        warn(message)
    text = calculation_renderer(fmt, output.output)(result)
    emit(text, output.output, inputs)


def refuse_a_terminal(what: str) -> None:
    """Reading stdin from a terminal would wait for typing: a usage error instead."""
    if sys.stdin.isatty():
        raise click.UsageError(f"{what} reads standard input, which is a terminal: pipe joint "
                               "states in (ros2 topic echo --once /joint_states | robodyn …)")


def joint_state(robot: Robot, state: StateOptions, uses: tuple[str, ...],
                base: BaseOptions | None = None, stance: StanceOptions | None = None
                ) -> Posture:
    """The state a command computes at (`calc.posture.joint_state`), from its options and
    from --state if given.

    --state gives q (position), and where the command uses them q̇ (velocity) and the
    effort ("measured" τ, or "tau" to apply); an explicit --qd or --tau wins over the
    state's, and --q (or --srdf, --stance) with --state is a usage error. Without
    --state, the commands that take an SRDF (`stance`) start from its stance.
    """
    stance = stance or StanceOptions()
    pose = base.base_pose if base else None
    if state.state == "-" and not (state.q or stance.srdf or stance.stance):
        refuse_a_terminal("--state -")
    if state.state is None and (stance.srdf or stance.stance):
        given = posture(robot, state.q, base or BaseOptions(), stance, state=state)
        if given.q is None:
            raise click.UsageError("--q is required")
        return given
    with usage_errors():
        return robot.posture(state.q, uses, state=state.state, srdf=stance.srdf,
                             stance=stance.stance, qd=state.qd, qdd=state.qdd,
                             tau=state.tau, base_pose=pose)


@cli.command()
@robot_argument()
@state_options("q")
@state_option
@load_options
@wrench_options(frame_required=False)
@body_options()
@output_options
def gravity(robot: str, sources: SourceOptions, state: StateOptions, load: LoadOptions,
            wrench: WrenchOptions, base: BaseOptions, contacts: ContactOptions,
            stance: StanceOptions, output: OutputOptions) -> None:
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
    loaded = load_robot(robot, sources, load, base)
    given = joint_state(loaded, state, ("measured",), base, stance)
    result = loaded.gravity(given.q, frame=wrench.frame, force=wrench.force,
                            moment=wrench.moment, reference=wrench.reference,
                            measured=given.measured, base_pose=given.base_pose,
                            contacts=list(contacts.contacts) or None,
                            friction_coefficient=contacts.mu)
    render(told(result, given), output, inputs_of(robot, load.rotors, state.state,
                                                  stance.srdf, loaded=loaded))


@cli.command()
@robot_argument()
@state_options("q")
@state_option
@wrench_options(frame_required=True)
@load_options
@body_options()
@output_options
def wrench(robot: str, sources: SourceOptions, state: StateOptions, wrench: WrenchOptions,
           load: LoadOptions, base: BaseOptions, contacts: ContactOptions,
           stance: StanceOptions, output: OutputOptions) -> None:
    """Joint torques τ = Jᵀ F that balance a wrench the robot exerts at a frame.

    F is the wrench the robot exerts on its environment (pushing down on a table is a
    force along -z in world axes); the output names the reference used. With --payload,
    τ also carries the payload's weight (the robot's own weight is left out: see gravity).

    With --state, q comes from a joint state. A floating robot (--base floating): its base
    takes the rest of Jᵀ F (its wrench is shown), or the --contact frames do.

    \b
    Examples:
      robodyn wrench ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --frame tool0 --force "0 0 -50"
      echo '{"pivot": 0.5}' | robodyn wrench pendulum --state - --frame bob --force "1 0 0"
    """
    if wrench.force is None and wrench.moment is None:
        raise click.UsageError("give --force and/or --moment")
    loaded = load_robot(robot, sources, load, base)
    if not state.state and state.q is None and not stance.srdf and loaded.joints:
        raise click.UsageError("--q is required")
    given = joint_state(loaded, state, (), base, stance)
    result = loaded.wrench(given.q, frame=wrench.frame, force=wrench.force,
                           moment=wrench.moment, reference=wrench.reference,
                           base_pose=given.base_pose,
                           contacts=list(contacts.contacts) or None,
                           friction_coefficient=contacts.mu)
    render(told(result, given), output, inputs_of(robot, load.rotors, state.state,
                                                  stance.srdf, loaded=loaded))
