"""The settings `check` and `report` share: options, [tool.robodyn], and the command line.

Each option is defined once (`check_settings_options`); `check_settings` merges the
configuration found upward from the working directory with the command line (which
wins) into `CheckOptions`; `command_line` is the command as the user ran it, for
reports.
"""

from __future__ import annotations

import os
import shlex
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import click
from click.core import ParameterSource

from robodyn.calc.check_settings import CheckSettings
from robodyn.calc.loading import make_payload
from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    SourceOptions,
    StanceOptions,
)
from robodyn.checks.config import find_pyproject, load_config, option_fields
from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import expand
from robodyn.cli.completion import complete_contact
from robodyn.cli.options import CONTACT_NORMAL, FILE, gather, gather_body, lock_option
from robodyn.description.packages import Sources
from robodyn.values import units
from robodyn.values.coerce import as_vector

if TYPE_CHECKING:
    from robodyn.model import Payload

FAIL_ON = ("error", "warning", "never")
T = TypeVar("T")


def stance_options(function: Callable) -> Callable:
    """--base, --contact, --friction-coefficient, --srdf, --stance: how check and report
    judge a floating robot (the whole body; the stance's balance): `base`, `contacts`,
    `stance`."""
    function = gather_body(function)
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
    """--select … --no-config: what to judge, how to sample and simulate, the config;
    with the command's --fail-on and --jobs, one `settings` (CheckSettings)."""
    function = gather("settings", CheckSettings, (
        "select", "ignore", "samples", "seed", "integrator", "dt", "duration", "lock",
        "config_path", "no_config", "fail_on", "jobs"))(function)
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
    names = [part for value in values for part in value.split(",") if part.strip()]
    try:
        return expand(names)
    except ValueError as exc:
        raise click.BadParameter(f"no rule or family '{exc}'", param_hint=option) from None


def configured_settings(settings: CheckSettings, jobs: int | None = None
                        ) -> tuple[CheckOptions, str | None, Path | None]:
    """The [tool.robodyn] settings --config names or that are found upward (none with
    --no-config) as CheckOptions (`jobs` unless they set it); the fail-on they set; the
    file read."""
    found = None if settings.no_config else (
        Path(settings.config_path) if settings.config_path else find_pyproject(Path.cwd()))
    fields, fail_on = option_fields(load_config(found)) if found else ({}, None)
    if jobs is not None:
        fields.setdefault("jobs", jobs)
    return CheckOptions(**fields), fail_on, found


def check_settings(settings: CheckSettings, load: LoadOptions, sources: SourceOptions,
                   base: BaseOptions, contacts: ContactOptions, stance: StanceOptions,
                   fail_on_default: str = "error") -> tuple[CheckOptions, str, Path | None]:
    """CheckOptions from [tool.robodyn] overridden by the command line, --fail-on, and
    the configuration file used (or None)."""
    configured, configured_fail_on, found = configured_settings(
        settings, max(1, min(os.cpu_count() or 1, 8)))
    fail_on = settings.fail_on or configured_fail_on or fail_on_default
    gravity, payload = _loads(load)
    options = replace(
        configured,
        samples=given(settings.samples, configured.samples),
        seed=given(settings.seed, configured.seed),
        integrator=given(settings.integrator, configured.integrator),
        dt=given(settings.dt, configured.dt),
        duration=given(settings.duration, configured.duration),
        jobs=given(settings.jobs, configured.jobs),
        base=given(base.base, configured.base),
        friction_coefficient=given(contacts.friction_coefficient,
                                   configured.friction_coefficient),
        srdf=given(stance.srdf, configured.srdf),
        stance=given(stance.stance, configured.stance),
        contacts=contacts.contacts or configured.contacts,
        select=(frozenset(_codes(settings.select, "--select")) if settings.select
                else configured.select),
        ignore=(configured.ignore | _codes(settings.ignore, "--ignore") if settings.ignore
                else configured.ignore),
        lock=(tuple(j for value in settings.lock for j in value.split(","))
              if settings.lock else configured.lock),
        gravity=given(gravity, configured.gravity),
        payload=given(payload, configured.payload),
        sources=Sources.of(sources.xacro_args, sources.package_paths))
    return options, fail_on, found


def given(value: T | None, default: T) -> T:
    """The command line's value, or (where it gives none) the configured one."""
    return default if value is None else value


def _loads(load: LoadOptions) -> tuple[tuple[float, float, float] | None, Payload | None]:
    """Gravity [m/s²] and the payload from the command line (None where not given)."""
    gravity = None
    if load.gravity:
        gx, gy, gz = (float(v) for v in as_vector(load.gravity, units.ACCELERATION,
                                                  "--gravity", 3))
        gravity = (gx, gy, gz)
    if load.payload_details_without_mass():
        raise click.UsageError("--payload-frame, --payload-com and --payload-inertia need "
                               "--payload MASS")
    payload = (make_payload(load.payload, load.payload_frame, load.payload_com,
                            load.payload_inertia) if load.payload else None)
    return gravity, payload


def command_line() -> str:
    """The running command as a user would type it again: `robodyn COMMAND` and every
    argument and option given on the command line, in the command's order."""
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
