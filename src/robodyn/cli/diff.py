"""`robodyn diff`: what a change to a URDF does to the robot's dynamics, for a review."""

from __future__ import annotations

import sys

import click

from robodyn.calc.options import SourceOptions
from robodyn.cli import cli
from robodyn.cli.completion import complete_frame, complete_robot
from robodyn.cli.options import FILE_OR_DASH, source_options
from robodyn.cli.output import emit, resolve_format
from robodyn.cli.settings import FAIL_ON
from robodyn.files import check_output
from robodyn.render import diff_renderer

DIFF_FORMATS = ("table", "md", "json", "sarif", "github")


@cli.command()
@click.argument("old", metavar="OLD", shell_complete=complete_robot)
@click.argument("new", metavar="NEW", shell_complete=complete_robot)
@source_options
@click.option("--q", metavar="VECTOR", help="The pose of the gravity torques (new robot's "
              "joints; default 0).")
@click.option("--trajectory", metavar="RUN", help="A run both robots follow: the change in "
              "peak and RMS torque and peak/limit per joint.")
@click.option("--payload", metavar="MASS", help="A payload both robots carry, e.g. \"2 kg\".")
@click.option("--payload-frame", metavar="FRAME", shell_complete=complete_frame,
              help="Frame of the payload and of the capacity (default: the end effector).")
@click.option("--format", "fmt", type=click.Choice(DIFF_FORMATS), default=None,
              help="Default: from --output's suffix, else table. md: a pull-request "
                   "comment; sarif and github: the introduced findings only.")
@click.option("--output", "-o", type=FILE_OR_DASH, metavar="FILE",
              help="Write to FILE (atomically); - is stdout.")
@click.option("--fail-on", type=click.Choice(FAIL_ON), default="error", show_default=True,
              help="Exit 1 when a finding the change introduced is at or above this.")
@click.option("--fail-above", "fail_above", multiple=True, metavar="\"QUANTITY PERCENT\"",
              help="Exit 1 when gravity, peak-torque or payload-capacity changes by more, "
                   "e.g. \"gravity 10%\"; repeatable.")
@click.option("--samples", type=click.IntRange(16, 100_000), default=2048, show_default=True,
              help="Poses sampled for the worst gravity change (then descended).")
@click.option("--seed", type=click.IntRange(0, 2**32 - 1), default=0, show_default=True,
              help="Seed of the samples.")
def diff(old: str, new: str, sources: SourceOptions, q: str | None, trajectory: str | None,
         payload: str | None, payload_frame: str | None, fmt: str | None, output: str | None,
         fail_on: str, fail_above: tuple[str, ...], samples: int, seed: int) -> None:
    """Compare two versions of a robot: semantic changes, dynamic consequences, and the
    findings the change introduced.

    OLD and NEW are each a .urdf or .urdf.xacro file, a bundled robot, or REV:path (the
    file at a git revision, read from the repository holding path, with its package's
    includes and meshes, and the repository's other packages', at that revision).
    Reformatting is no change. Exit 0: nothing introduced at or above --fail-on and no
    --fail-above exceeded; 1: something is;
    3: bad input (a revision or file that does not exist, not a robot, two unrelated
    robots).

    \b
    Example:
      robodyn diff origin/main:urdf/arm.urdf.xacro urdf/arm.urdf.xacro --format md
      robodyn diff HEAD~1:robot.urdf robot.urdf --fail-above "gravity 10%"
    """
    # Dispatch point: robodyn.calc.diff loads numpy and Pinocchio, which `robodyn --help`
    # must not.
    from robodyn.calc.diff import diff as compute

    fmt = resolve_format(fmt, output, DIFF_FORMATS, "table")
    if output not in (None, "-"):
        check_output(output, [old, new])
    result = compute(old, new, q=q, trajectory=trajectory, payload=payload,
                     payload_frame=payload_frame, fail_on=fail_on, fail_above=fail_above,
                     xacro_args=sources.xacro_args, package_paths=sources.package_paths,
                     samples=samples, seed=seed)
    emit(diff_renderer(fmt)(result), output)
    sys.exit(result.exit_code())
