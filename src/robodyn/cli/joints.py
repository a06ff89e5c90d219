"""`robodyn joints`: the order, types, limits and frames that positional vectors follow."""

from __future__ import annotations

import click

from robodyn.calc.options import BaseOptions, LoadOptions, OutputOptions, SourceOptions
from robodyn.cli import cli
from robodyn.cli.calculate import inputs_of, load_robot, render
from robodyn.cli.options import output_options, robot_argument


@cli.command()
@robot_argument()
@click.option("--base", type=click.Choice(["fixed", "floating"]),
              help="fixed: the root link welded to the world (default); floating: a free "
                   "body (a URDF rooted on a floating joint needs it).")
@output_options
def joints(robot: str, sources: SourceOptions, base: str | None,
           output: OutputOptions) -> None:
    """The robot's joints in the order every vector follows, with type, limits and links.

    Positional values (--q "0 0.5 …") are matched to joints in this order, which is the
    URDF file's; mimic joints follow their drivers and take no value. A URDF rooted on a
    floating joint is listed with --base floating.

    \b
    Example:
      robodyn joints ir6
    """
    loaded = load_robot(robot, sources, LoadOptions(), BaseOptions(base=base))
    render(loaded.joint_table(), output, inputs_of(robot, loaded=loaded))
