"""`robodyn joints`: the order, types, limits and frames that positional vectors follow."""

from __future__ import annotations

from typing import Any

from robodyn.cli import cli
from robodyn.cli.calculate import load_robot, render
from robodyn.cli.options import command_options, output_options, robot_argument


@cli.command()
@robot_argument()
@output_options
@command_options
def joints(options: dict[str, Any]) -> None:
    """The robot's joints in the order every vector follows, with type, limits and links.

    Positional values (--q "0 0.5 …") are matched to joints in this order, which is the
    URDF file's; mimic joints follow their drivers and take no value.

    \b
    Example:
      robodyn joints ir6
    """
    robot = load_robot(options)
    render(robot.joint_table(), options)
