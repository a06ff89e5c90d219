"""The settings `check` and `report` share: options, [tool.robodyn], and the command line.

Each option is defined once (`check_settings_options`); `check_settings` merges the
configuration found upward from the working directory with the command line (which
wins) into `CheckOptions`; `command_line` is the command as the user ran it, for
reports.
"""

from __future__ import annotations

import shlex
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from robodyn.cli.options import CONTACT_NORMAL, FILE, contact_texts, lock_option

FAIL_ON = ("error", "warning", "never")


def stance_options(function: Callable) -> Callable:
    """--base, --contact, --friction-coefficient, --srdf, --stance: how check and report
    judge a floating robot (the whole body; the stance's balance)."""
    from robodyn.cli.completion import complete_contact

    options = [
        click.option("--base", type=click.Choice(["fixed", "floating"]),
                     help="floating: judge the whole body, base included (nothing is "
                          "welded)."),
        click.option("--contact", "contacts", multiple=True, metavar="FRAME[:point|:6d][@N]",
                     shell_complete=complete_contact,
                     help="With --base floating: a frame the robot stands on; the stance's "
                          "balance is judged (repeatable)."),
        click.option("--friction-coefficient", type=click.FloatRange(min=0.0),
                     help="μ the stance's contacts are judged against (0.5)."),
        CONTACT_NORMAL,
        click.option("--srdf", type=FILE, metavar="FILE",
                     help="An SRDF whose --stance is the stance judged (default: joints "
                          "at 0)."),
        click.option("--stance", metavar="NAME", help="A <group_state> of --srdf."),
    ]
    for option in reversed(options):
        function = option(function)
    return function


def check_settings_options(function: Callable) -> Callable:
    """--select … --no-config: what to judge, how to sample and simulate, the config."""
    options = [
        click.option("--select", multiple=True, metavar="RULES",
                     help="Only these rules: codes, prefixes or families, comma-separated."),
        click.option("--ignore", multiple=True, metavar="RULES", help="Skip these rules."),
        click.option("--samples", type=click.IntRange(1, 100000),
                     help="Configurations sampled (16)."),
        click.option("--seed", type=click.IntRange(0, 2**32 - 1),
                     help="Seed of the sampled configurations (0)."),
        click.option("--integrator", type=click.Choice(["rk4", "euler", "semi-implicit"]),
                     help="Integrator of the energy-drift simulation (rk4)."),
        click.option("--dt", type=click.FloatRange(min=1e-7, max=1.0),
                     help="Its step [s] (0.001)."),
        click.option("--duration", type=click.FloatRange(min=0.0, max=3600.0),
                     help="Its length [s] (1)."),
        lock_option("Hold a joint in the simulation."),
        click.option("--config", "config_path", type=FILE,
                     help="A pyproject.toml to read [tool.robodyn] from (default: found "
                          "upward, up to the repository root)."),
        click.option("--no-config", is_flag=True,
                     help="Ignore any [tool.robodyn] configuration."),
    ]
    for option in reversed(options):
        function = option(function)
    return function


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


def check_settings(options: dict[str, Any], fail_on_default: str = "error"
                   ) -> tuple[Any, str, Path | None]:
    """CheckOptions from [tool.robodyn] overridden by the command line, --fail-on, and
    the configuration file used (or None)."""
    import os

    from robodyn.checks.options import CheckOptions

    settings, configured, found = configured_settings(options)
    fail_on = options["fail_on"] or configured or fail_on_default
    for name in ("samples", "seed", "integrator", "dt", "duration", "jobs", "base",
                 "friction_coefficient", "srdf", "stance"):
        if options.get(name) is not None:
            settings[name] = options[name]
    if options.get("contacts"):
        settings["contacts"] = contact_texts(options)
    settings.setdefault("jobs", max(1, min(os.cpu_count() or 1, 8)))
    if options["select"]:
        settings["select"] = _codes(options["select"], "--select")
    if options["ignore"]:
        settings["ignore"] = set(settings.get("ignore", set())) | _codes(options["ignore"],
                                                                        "--ignore")
    if options["lock"]:
        settings["lock"] = [j for value in options["lock"] for j in value.split(",")]
    settings.update(_loads(options))
    if "xacro_args" in options or "package_paths" in options:
        from robodyn.description.packages import Sources

        settings["sources"] = Sources.of(options.get("xacro_args"),
                                         options.get("package_paths"))
    for name in ("select", "ignore", "lock", "contacts"):
        if name in settings:
            settings[name] = (tuple(settings[name]) if name in ("lock", "contacts")
                              else frozenset(settings[name]))
    return CheckOptions(**settings), fail_on, found


def _loads(options: dict[str, Any]) -> dict[str, Any]:
    """Gravity and payload from the command line, SI."""
    from robodyn.calc.loading import make_payload
    from robodyn.values import units
    from robodyn.values.coerce import as_vector

    loads: dict[str, Any] = {}
    if options.get("gravity"):
        loads["gravity"] = tuple(as_vector(options["gravity"], units.ACCELERATION,
                                           "--gravity", 3))
    extras = [name for name in ("payload_frame", "payload_com", "payload_inertia")
              if options.get(name)]
    if not options.get("payload") and extras:
        raise click.UsageError("--payload-frame, --payload-com and --payload-inertia need "
                               "--payload MASS")
    if options.get("payload"):
        loads["payload"] = make_payload(options["payload"], options.get("payload_frame"),
                                        options.get("payload_com"),
                                        options.get("payload_inertia"))
    return loads


def command_line() -> str:
    """The running command as a user would type it again: `robodyn COMMAND` and every
    argument and option given on the command line, in the command's order."""
    from click.core import ParameterSource

    ctx = click.get_current_context()
    parts = ["robodyn", ctx.info_name or ""]
    for param in ctx.command.params:
        name = param.name or ""
        if ctx.get_parameter_source(name) is not ParameterSource.COMMANDLINE:
            continue
        value = ctx.params[name]
        if isinstance(value, dict):  # NAME:=VALUE or NAME=DIR pairs, as typed
            separator = ":=" if ":=" in (param.metavar or "") else "="
            value = [f"{key}{separator}{item}" for key, item in value.items()]
        values = list(value) if isinstance(value, tuple | list) else [value]
        if isinstance(param, click.Argument):
            parts += [str(v) for v in values]
            continue
        flag = max(param.opts, key=len)
        if getattr(param, "is_flag", False):
            parts.append(flag)
            continue
        for item in values:
            parts += [flag, str(item)]
    return shlex.join(parts)
