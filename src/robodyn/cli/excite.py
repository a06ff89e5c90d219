"""`robodyn excite`: an excitation trajectory for identifying a robot's parameters."""

from __future__ import annotations

import click

from robodyn.calc.options import LoadOptions, OutputOptions, SourceOptions
from robodyn.cli import cli
from robodyn.cli.calculate import inputs_of, load_robot
from robodyn.cli.options import (
    CALCULATION_FORMATS,
    FILE,
    FILE_OR_DASH,
    output_record,
    robot_argument,
)
from robodyn.cli.output import check_summary, emit, resolve_format, warn
from robodyn.render import calculation_renderer


@cli.command()
@robot_argument()
@click.option("--duration", metavar="T", default="10 s", show_default=True,
              help="Length [s]: a whole number of base periods.")
@click.option("--harmonics", type=int, default=5, show_default=True,
              help="Harmonics K of the Fourier series (2 … 50).")
@click.option("--base-frequency", metavar="F",
              help="Base frequency [Hz] (default 1/T: one period).")
@click.option("--rate", metavar="R", default="100 Hz", show_default=True,
              help="Rows per second of the written trajectory.")
@click.option("--seed", type=click.IntRange(0, 2**32 - 1), default=0, show_default=True,
              help="Seed of the random starts (the result is the same for a seed).")
@click.option("--margin", default="10%", show_default=True,
              help="Share of each limit kept free (position about the range's middle).")
@click.option("--acceleration-limit", metavar="A",
              help="|q̈| limit [rad/s²|m/s²], one for all joints (in each joint's "
                   "dimension), one per joint, or NAME=VALUE for some (others unlimited).")
@click.option("--max-seconds", metavar="S", default="120 s", show_default=True,
              help="Longest optimisation allowed, estimated from the measured cost of "
                   "one evaluation before the search (refused beyond).")
@click.option("--output", "-o", type=FILE, metavar="TRAJ",
              help="Write t, q_<joint>, qd_<joint>, qdd_<joint> to TRAJ (.csv or .parquet).")
@click.option("--summary", type=FILE_OR_DASH, metavar="FILE",
              help="Write the summary to FILE (format from its suffix) instead of stdout.")
@click.option("--format", "fmt", type=click.Choice(CALCULATION_FORMATS),
              help="Format of the summary (default: from --summary's suffix, else table).")
@output_record
def excite(robot: str, sources: SourceOptions, duration: str, harmonics: int,
           base_frequency: str | None, rate: str, seed: int, margin: str,
           acceleration_limit: str | None, max_seconds: str, output: OutputOptions) -> None:
    """Write an excitation trajectory whose regressor is well conditioned.

    A finite Fourier series per joint (Swevers et al. 1997) that starts and ends at rest,
    keeps --margin inside the URDF's position and velocity limits (and
    --acceleration-limit), stays clear of self-collision and the ground where the URDF
    has primitive collision shapes, and minimises the condition number of the
    column-scaled base regressor (Pinocchio's, plus rotor inertia and friction per
    joint) over its samples, by scipy's SLSQP from the best of 20 seeded random
    trajectories. The summary compares it with those random trajectories.

    \b
    Examples:
      robodyn excite ir6 --duration 10s -o excite.csv
      robodyn inverse ir6 --trajectory excite.csv
    """
    loaded = load_robot(robot, sources, LoadOptions())
    files = inputs_of(robot, loaded=loaded)
    check_summary(output, files, CALCULATION_FORMATS)
    summary = loaded.excite(duration=duration, harmonics=harmonics,
                            base_frequency=base_frequency, rate=rate, seed=seed,
                            margin=margin, acceleration_limit=acceleration_limit,
                            output=output.output, inputs=files, max_seconds=max_seconds)
    fmt = resolve_format(output.fmt, output.summary, CALCULATION_FORMATS, "table",
                         "--summary")
    for message in summary.warnings:
        warn(message)
    text = calculation_renderer(fmt, output.summary)(summary)
    if output.summary is None and output.output == "-":  # stdout carries the trajectory
        click.echo(text, nl=False, err=True)
    else:
        emit(text, output.summary, files)
