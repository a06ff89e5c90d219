"""inverse --trajectory: τ(t) of a run to --output, its summary to stdout or --summary."""

from __future__ import annotations

import sys
from dataclasses import dataclass

import click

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
from robodyn.calc.run_options import RunReadingOptions
from robodyn.cli.calculate import inputs_of, load_robot, refuse_a_terminal
from robodyn.cli.options import CALCULATION_FORMATS, lock_items
from robodyn.cli.output import check_summary, emit, resolve_format, warn
from robodyn.cli.progress import progress_bar
from robodyn.render import calculation_renderer
from robodyn.runs.open import HELD_NOTES


@dataclass(frozen=True)
class Trajectory:
    """Everything `inverse` was given, when it is given --trajectory (the options that
    clash with a run are refused from here)."""

    robot: str
    sources: SourceOptions
    state: StateOptions
    load: LoadOptions
    wrench: WrenchOptions
    terms: bool
    matrices: bool
    run: RunReadingOptions
    lock: tuple[str, ...]
    fail_on_limits: bool
    base: BaseOptions
    contacts: ContactOptions
    stance: StanceOptions
    output: OutputOptions


def refuse_trajectory_options(run: RunReadingOptions, lock: tuple[str, ...],
                              fail_on_limits: bool, output: OutputOptions) -> None:
    """Options that only go with --trajectory are a usage error without it."""
    given = (("summary", output.summary), ("fail_on_limits", fail_on_limits),
             ("lock", lock), ("topic", run.topic), ("time_source", run.time_source),
             ("trajectory_units", run.trajectory_units), ("smooth", run.smooth))
    for name, value in given:
        if value:
            raise click.UsageError(f"--{name.replace('_', '-')} goes with --trajectory")


def _clashing(given: Trajectory) -> list[str]:
    """The options of one state that a run cannot take, in the order they are named."""
    values = (("qd", given.state.qd), ("qdd", given.state.qdd),
              ("force", given.wrench.force), ("moment", given.wrench.moment),
              ("frame", given.wrench.frame), ("state", given.state.state),
              ("base_pose", given.base.base_pose), ("base_twist", given.base.base_twist),
              ("base_acc", given.base.base_acc), ("srdf", given.stance.srdf),
              ("terms", given.terms), ("matrices", given.matrices))
    return [f"--{name.replace('_', '-')}" for name, value in values if value]


def inverse_trajectory(given: Trajectory) -> None:
    """τ(t) to --output, the summary to stdout (or stderr when τ(t) is on stdout) or to
    --summary; --fail-on-limits exits 1 when a limit is exceeded."""
    clashing = _clashing(given)
    if clashing:
        raise click.UsageError(f"{clashing[0]} does not go with --trajectory")
    run, output = given.run, given.output
    assert run.trajectory is not None
    if run.trajectory == "-":
        refuse_a_terminal("--trajectory -")
    robot = load_robot(given.robot, given.sources, given.load, given.base)
    inputs = inputs_of(given.robot, given.load.rotors, run.trajectory, loaded=robot)
    check_summary(output, inputs, CALCULATION_FORMATS)
    with progress_bar("inverse dynamics") as bar:
        summary = robot.inverse_trajectory(
            run.trajectory, output=output.output, inputs=inputs,
            on_progress=bar, topic=run.topic, time_source=run.time_source or "auto",
            units=run.trajectory_units, smooth=run.smooth or "auto",
            contacts=list(given.contacts.contacts),
            friction_coefficient=given.contacts.mu,
            hold=given.state.q, lock=lock_items(given.lock))
    target = output.summary
    fmt = resolve_format(output.fmt, target, CALCULATION_FORMATS, "table", "--summary")
    for message in summary.warnings:
        warn(message)
    for note in summary.notes:
        if note.startswith(HELD_NOTES):
            click.echo(f"note: {note}", err=True)
    text = calculation_renderer(fmt, target)(summary)
    if target is None and output.output == "-":
        click.echo(text, nl=False, err=True)  # stdout carries τ(t)
    else:
        emit(text, target, inputs)
    if given.fail_on_limits and summary.info.get("limits_exceeded"):
        sys.exit(1)
