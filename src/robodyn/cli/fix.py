"""`robodyn fix`: write the sure corrections of a URDF's mass properties."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

import click

from robodyn.api import fix as plan_fix
from robodyn.calc.check_settings import CheckSettings
from robodyn.calc.options import SourceOptions
from robodyn.cli import cli
from robodyn.cli.options import FILE, FILE_OR_DASH, gather, robot_argument
from robodyn.cli.output import check_suffix
from robodyn.cli.settings import configured_settings
from robodyn.description.packages import Sources
from robodyn.description.samples import resolve_robot, samples_dir
from robodyn.description.xml import read_bytes
from robodyn.errors import InputError, visible
from robodyn.files import write_bytes
from robodyn.render.fix import render_fix_report

if TYPE_CHECKING:
    from robodyn.checks.fix import FixPlan


@cli.command()
@robot_argument()
@click.option("--diff", "as_diff", is_flag=True,
              help="Print the corrections as a unified diff on stdout (the default).")
@click.option("--output", "-o", type=FILE_OR_DASH,
              metavar="FILE", help="Write the corrected URDF to FILE (atomically, never "
                                   "over the input); - is stdout.")
@click.option("--in-place", is_flag=True, help="Correct the file itself (atomically).")
@click.option("--from-meshes", is_flag=True,
              help="Each link's inertia from its collision (else visual) mesh filled "
                   "uniformly with its mass; links whose mesh is missing or open are "
                   "refused.")
@click.option("--fail-on", type=click.Choice(["error", "warning", "never"]),
              help="Exit 1 when the corrected file still has a finding of the link rules "
                   "at or above this (default error).")
@click.option("--config", "config_path", type=FILE,
              help="A pyproject.toml to read [tool.robodyn] from (default: found upward).")
@click.option("--no-config", is_flag=True, help="Ignore any [tool.robodyn] configuration.")
@gather("settings", CheckSettings, ("config_path", "no_config", "fail_on"))
def fix(robot: str, sources: SourceOptions, as_diff: bool, output: str | None,
        in_place: bool, from_meshes: bool, settings: CheckSettings) -> None:
    """Correct the mass properties that have a sure correction; say why for the rest.

    Sure corrections: a mass in grams (U002) or an inertia in kg·mm² (U003) divided
    back, a tensor far from its shapes' recomputed from them (G002), and the nearest
    valid tensor for a slightly broken one (I002, I003). Only those attribute values
    change; formatting, comments and line count stay. The input is never modified
    without --in-place. Each change, and each finding left alone, is listed on stderr.
    A .urdf.xacro is refused (its values can be expressions): fix the expanded URDF.
    Exit 0: the corrected file has no link-rule finding at or above --fail-on; 1: it
    has; 3: the URDF cannot be read.

    \b
    Examples:
      robodyn fix arm.urdf                       # the diff, on stdout
      robodyn fix arm.urdf -o arm.fixed.urdf
      robodyn fix arm.urdf --in-place
      robodyn fix arm.urdf --from-meshes -o arm.meshes.urdf
    """
    chosen = [flag for flag, value in (("--diff", as_diff), ("--output", output),
                                       ("--in-place", in_place)) if value]
    if len(chosen) > 1:
        raise click.UsageError(f"{chosen[0]} and {chosen[1]} exclude each other")
    check_suffix("--output", output, (".urdf", ".xml"), "the corrected URDF")
    configured, configured_fail_on, _ = configured_settings(settings)
    configured = replace(configured, sources=Sources.of(sources.xacro_args,
                                                        sources.package_paths))
    fail_on = settings.fail_on or configured_fail_on or "error"
    plan = plan_fix(robot, options=configured, from_meshes=from_meshes)
    if in_place:
        _write_in_place(plan, robot)
    elif output:
        _write_output(plan, output, robot)
    else:  # the file's own bytes where its encoding allows: patch applies it
        sys.stdout.flush()
        sys.stdout.buffer.write(plan.diff_bytes())
        sys.stdout.flush()
    click.echo(visible(render_fix_report(plan)), err=True, nl=False)
    sys.exit(plan.exit_code(fail_on))


def _resolved(robot: str) -> Path:
    return resolve_robot(robot)[0]


def _write_output(plan: FixPlan, output: str, robot: str) -> None:
    """The corrected bytes to FILE (atomically, never over the input) or stdout."""
    if output == "-":
        sys.stdout.buffer.write(plan.fixed)
        sys.stdout.flush()
        return
    write_bytes(output, plan.fixed, [str(_resolved(robot))])


def _write_in_place(plan: FixPlan, robot: str) -> None:
    """The corrected bytes over the input, atomically, if it is still what was read.

    Raises:
        InputError: a bundled robot, or a file that changed while it was being fixed.
    """
    path = _resolved(robot)
    if path.resolve().parent == samples_dir().resolve():
        raise InputError(f"{robot}: a bundled robot is part of robodyn and is not corrected "
                         "in place", f"write a copy: robodyn fix {robot} -o {robot}.urdf")
    if not plan.corrections:
        return
    if read_bytes(path) != plan.original:
        raise InputError(f"{plan.path}: the file changed while robodyn was fixing it; "
                         "nothing was written", "run robodyn fix again")
    write_bytes(path, plan.fixed, replacing=path)  # the URDF itself, never its other inputs
