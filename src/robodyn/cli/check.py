"""`robodyn check`: lint URDF mass properties and run the engineering diagnostics."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click

from robodyn.cli import cli
from robodyn.cli.completion import (
    complete_contact,
    complete_frame,
    complete_joint,
    complete_robot,
)
from robodyn.cli.options import command_options, source_options
from robodyn.cli.output import emit, resolve_format

CHECK_FORMATS = ("text", "json", "github", "sarif", "junit", "md", "html")


@cli.command()
@click.argument("robots", nargs=-1, required=True, metavar="ROBOT...",
                shell_complete=complete_robot)
@source_options
@click.option("--format", "fmt", type=click.Choice(CHECK_FORMATS),
              help="Report format (default: from --output's suffix, else text).")
@click.option("--output", "-o", type=click.Path(dir_okay=False, allow_dash=True),
              metavar="FILE", help="Write the report to FILE (atomically); - is stdout.")
@click.option("--fail-on", type=click.Choice(["error", "warning", "never"]),
              help="Exit 1 when a finding is at or above this (default error).")
@click.option("--select", multiple=True, metavar="RULES",
              help="Only these rules: codes, prefixes or families, comma-separated.")
@click.option("--ignore", multiple=True, metavar="RULES", help="Skip these rules.")
@click.option("--samples", type=click.IntRange(1, 100000), help="Configurations sampled (16).")
@click.option("--seed", type=click.IntRange(0, 2**32 - 1),
              help="Seed of the sampled configurations (0).")
@click.option("--integrator", type=click.Choice(["rk4", "euler", "semi-implicit"]),
              help="Integrator of the energy-drift simulation (rk4).")
@click.option("--dt", type=click.FloatRange(min=1e-7, max=1.0), help="Its step [s] (0.001).")
@click.option("--duration", type=click.FloatRange(min=0.0, max=3600.0),
              help="Its length [s] (1).")
@click.option("--lock", multiple=True, metavar="JOINT", shell_complete=complete_joint,
              help="Hold a joint in the simulation.")
@click.option("--gravity", metavar="\"GX GY GZ\"", help="Gravity [m/s²] (0 0 -9.81).")
@click.option("--payload", metavar="MASS", help="Assess a payload, e.g. \"5 kg\".")
@click.option("--payload-frame", metavar="FRAME", shell_complete=complete_frame,
              help="Frame carrying the payload.")
@click.option("--payload-com", metavar="\"X Y Z\"", help="Payload centre of mass [m].")
@click.option("--base", type=click.Choice(["fixed", "floating"]),
              help="floating: judge the whole body, base included (nothing is welded).")
@click.option("--contact", "contacts", multiple=True, metavar="FRAME[:point|:6d]",
              shell_complete=complete_contact,
              help="With --base floating: a frame the robot stands on; the stance's balance "
                   "is judged (repeatable).")
@click.option("--friction-coefficient", type=click.FloatRange(min=0.0),
              help="μ the stance's contacts are judged against (0.5).")
@click.option("--srdf", type=click.Path(dir_okay=False), metavar="FILE",
              help="An SRDF whose --stance is the stance judged (default: joints at 0).")
@click.option("--stance", metavar="NAME", help="A <group_state> of --srdf.")
@click.option("--jobs", "-j", type=click.IntRange(1, 64),
              help="Files checked at once (default: one per core).")
@click.option("--config", "config_path", type=click.Path(dir_okay=False),
              help="A pyproject.toml to read [tool.robodyn] from (default: found upward, "
                   "up to the repository root).")
@click.option("--no-config", is_flag=True, help="Ignore any [tool.robodyn] configuration.")
@command_options
def check(options: dict[str, Any]) -> None:
    """Lint URDF mass properties and run engineering diagnostics on the model.

    ROBOT is a .urdf or .urdf.xacro file, a folder (searched for both) or a bundled
    robot. A file
    that cannot be read is an error finding and the others are still checked; a folder
    with no URDF is an input error. Exit 0: nothing at or above --fail-on; 1: something
    is; 2: usage error; 3: bad input.

    \b
    Example:
      robodyn check ir6 scara --fail-on warning
    """
    from robodyn.checks.runner import check_paths, find_urdfs
    from robodyn.render import check_renderer

    settings, fail_on, config = _check_settings(options)
    fmt = resolve_format(options["fmt"], options["output"], CHECK_FORMATS, "text")
    paths = find_urdfs(options["robots"])
    if len(paths) >= 10 and sys.stderr.isatty():
        from robodyn.render.text import progress

        with progress(len(paths), "checking") as advance:
            report = check_paths(paths, settings, advance)
    else:
        report = check_paths(paths, settings)
    report.config = None if config is None else str(config)
    inputs = paths + ([str(config)] if config else [])
    emit(check_renderer(fmt)(report, fail_on), options["output"], inputs)
    sys.exit(report.exit_code(fail_on))


def _codes(values: tuple[str, ...], option: str) -> set[str]:
    """Rule codes from --select/--ignore values (comma-separated codes or families)."""
    from robodyn.checks.rules import expand

    names = [part for value in values for part in value.split(",") if part.strip()]
    try:
        return expand(names)
    except ValueError as exc:
        raise click.BadParameter(f"no rule or family '{exc}'", param_hint=option) from None


def configured_settings(options: dict[str, Any]
                        ) -> tuple[dict[str, Any], str | None, Path | None]:
    """The [tool.robodyn] settings --config names or that are found upward (none with
    --no-config), as CheckOptions fields; the fail-on they set; the file read."""
    from robodyn.checks.config import find_pyproject, load_config, option_fields

    if options["no_config"]:
        return {}, None, None
    found = (Path(options["config_path"]) if options["config_path"]
             else find_pyproject(Path.cwd()))
    if found is None:
        return {}, None, None
    return (*option_fields(load_config(found)), found)


def _check_settings(options: dict[str, Any]) -> tuple[Any, str, Path | None]:
    """CheckOptions from [tool.robodyn] overridden by the command line, --fail-on, and
    the configuration file used (or None)."""
    import os

    from robodyn.checks.options import CheckOptions
    from robodyn.errors import InputError
    from robodyn.inputs import units
    from robodyn.inputs.coerce import as_vector
    from robodyn.io.packages import Sources
    from robodyn.model import Payload

    settings, configured, found = configured_settings(options)
    fail_on = options["fail_on"] or configured or "error"
    for name in ("samples", "seed", "integrator", "dt", "duration", "jobs", "base",
                 "friction_coefficient", "srdf", "stance"):
        if options[name] is not None:
            settings[name] = options[name]
    if options["contacts"]:
        settings["contacts"] = list(options["contacts"])
    settings.setdefault("jobs", max(1, min(os.cpu_count() or 1, 8)))
    if options["select"]:
        settings["select"] = _codes(options["select"], "--select")
    if options["ignore"]:
        settings["ignore"] = set(settings.get("ignore", set())) | _codes(options["ignore"],
                                                                        "--ignore")
    if options["lock"]:
        settings["lock"] = [j for value in options["lock"] for j in value.split(",")]
    if options["gravity"]:
        settings["gravity"] = tuple(as_vector(options["gravity"], units.ACCELERATION,
                                              "--gravity", 3))
    if options["payload"]:
        com = (tuple(as_vector(options["payload_com"], units.LENGTH, "--payload-com", 3))
               if options["payload_com"] else (0.0, 0.0, 0.0))
        mass = as_vector(options["payload"], units.MASS, "--payload", 1)[0]
        if mass < 0:
            raise InputError(f"--payload: mass {mass:g} kg is negative")
        settings["payload"] = Payload(float(mass), options["payload_frame"], com)
    elif options["payload_frame"] or options["payload_com"]:
        raise click.UsageError("--payload-frame and --payload-com need --payload MASS")
    settings["sources"] = Sources.of(options["xacro_args"], options["package_paths"])
    for name in ("select", "ignore", "lock", "contacts"):
        if name in settings:
            settings[name] = (tuple(settings[name]) if name in ("lock", "contacts")
                              else frozenset(settings[name]))
    return CheckOptions(**settings), fail_on, found
