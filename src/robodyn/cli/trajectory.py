"""inverse --trajectory: τ(t) of a run to --output, its summary to stdout or --summary."""

from __future__ import annotations

import sys
from typing import Any

import click

from robodyn.cli.options import CALCULATION_FORMATS, contact_texts
from robodyn.cli.output import check_summary, emit, progress_bar, resolve_format, warn

READING_OPTIONS = ("topic", "time_source", "trajectory_units", "smooth")


def refuse_trajectory_options(options: dict[str, Any]) -> None:
    """Options that only go with --trajectory are a usage error without it."""
    for name in ("summary", "fail_on_limits", "lock", *READING_OPTIONS):
        if options.get(name):
            raise click.UsageError(f"--{name.replace('_', '-')} goes with --trajectory")


def inverse_trajectory(options: dict[str, Any]) -> None:
    """τ(t) to --output, the summary to stdout (or stderr when τ(t) is on stdout) or to
    --summary; --fail-on-limits exits 1 when a limit is exceeded."""
    from robodyn.calc.robot import FRICTION_COEFFICIENT
    from robodyn.cli.calculate import inputs_of, load_robot, refuse_a_terminal
    from robodyn.cli.options import lock_items
    from robodyn.render import calculation_renderer
    from robodyn.runs.open import HELD_NOTES

    clashing = [f"--{name.replace('_', '-')}" for name in (
        "qd", "qdd", "force", "moment", "frame", "state", "base_pose", "base_twist",
        "base_acc", "srdf") if options.get(name)]
    clashing += [f"--{n}" for n in ("terms", "matrices") if options[n]]
    if clashing:
        raise click.UsageError(f"{clashing[0]} does not go with --trajectory")
    output = options["output"]
    if options["trajectory"] == "-":
        refuse_a_terminal("--trajectory -")
    robot = load_robot(options)
    check_summary(options, inputs_of(options), CALCULATION_FORMATS)
    with progress_bar("inverse dynamics") as bar:
        summary = robot.inverse_trajectory(
            options["trajectory"], output=output, inputs=inputs_of(options),
            on_progress=bar, topic=options["topic"],
            time_source=options["time_source"] or "auto",
            units=options["trajectory_units"], smooth=options["smooth"] or "auto",
            contacts=contact_texts(options),
            friction_coefficient=options.get("friction_coefficient") or FRICTION_COEFFICIENT,
            hold=options["q"], lock=lock_items(options["lock"]))
    target = options["summary"]
    fmt = resolve_format(options["fmt"], target, CALCULATION_FORMATS, "table", "--summary")
    for message in summary.warnings:
        warn(message)
    for note in summary.notes:
        if note.startswith(HELD_NOTES):
            click.echo(f"note: {note}", err=True)
    text = calculation_renderer(fmt, target)(summary)
    if target is None and output == "-":
        click.echo(text, nl=False, err=True)  # stdout carries τ(t)
    else:
        emit(text, target, inputs_of(options))
    if options["fail_on_limits"] and summary.info.get("limits_exceeded"):
        sys.exit(1)
