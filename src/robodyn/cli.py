"""The `robodyn` command line: parse strings, call one library function, render, exit.

Exit codes: 0 success; 1 check found findings at or above --fail-on; 2 usage error;
3 input or model error (one `Error: …` line); 4 internal error.
Heavy modules (numpy, pinocchio, yourdfpy, pint, rich, pyarrow) are imported inside the
commands, so `robodyn --help` is instant.
"""

from __future__ import annotations

import functools
import os
import sys
from collections.abc import Callable
from typing import Any

import click

from robodyn import __version__
from robodyn.errors import RobodynError

EXIT_INPUT_ERROR = 3
EXIT_INTERNAL_ERROR = 4


class RobodynGroup(click.Group):
    """A click group that turns our errors into one line and the contract's exit code."""

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except RobodynError as exc:
            click.echo(f"Error: {exc}", err=True)
            ctx.exit(EXIT_INPUT_ERROR)
        except (click.exceptions.Exit, click.ClickException, click.Abort):
            raise
        except Exception as exc:
            if (ctx.obj or {}).get("debug") or os.environ.get("ROBODYN_DEBUG"):
                raise
            first = str(exc).splitlines()[0] if str(exc) else ""
            click.echo(f"Internal error: {type(exc).__name__}: {first}; "
                       "rerun with --debug for a traceback", err=True)
            ctx.exit(EXIT_INTERNAL_ERROR)


@click.group(cls=RobodynGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--debug", is_flag=True, help="Show a traceback for internal errors.")
@click.version_option(__version__, prog_name="robodyn")
@click.pass_context
def cli(ctx: click.Context, debug: bool) -> None:
    """Robot dynamics at the terminal: torques, accelerations, holding torques, Jᵀ F.

    ROBOT is a .urdf file or a bundled sample robot: pendulum, two_link_arm, ir6, scara.
    Values take units ("30 deg", "100 mm", "5 N*m"); plain numbers are SI.

    \b
    Example:
      robodyn gravity ir6 --q "0, -45 deg, 90 deg, 0, 0, 0"
    """
    ctx.obj = {"debug": debug}


def warn(message: str) -> None:
    """A warning on stderr."""
    click.echo(f"warning: {message}", err=True)


# ---------------------------------------------------------------- shared options

def robot_argument(required: bool = True) -> Callable:
    return click.argument("robot", required=required, metavar="ROBOT" if required else "[ROBOT]")


def state_options(*names: str) -> Callable:
    """--q, --qd, --qdd, --tau as asked: per-joint vectors with optional units."""
    texts = {
        "q": "Joint positions: one per joint [rad|m], or name=value pairs.",
        "qd": "Joint velocities [rad/s|m/s] (default 0).",
        "qdd": "Joint accelerations [rad/s²|m/s²] (default 0).",
        "tau": "Applied joint torques [N·m|N].",
    }

    def decorate(function: Callable) -> Callable:
        for name in reversed(names):
            function = click.option(f"--{name}", name, metavar="VECTOR", help=texts[name])(
                function)
        return function
    return decorate


def load_options(function: Callable) -> Callable:
    """Gravity, payload, rotor inertia and friction options."""
    options = [
        click.option("--gravity", metavar="\"GX GY GZ\"",
                     help="Gravity in the world frame [m/s²] (default \"0 0 -9.81\")."),
        click.option("--payload", metavar="MASS", help="Payload mass, e.g. \"2 kg\"."),
        click.option("--payload-frame", metavar="FRAME",
                     help="Frame carrying the payload (default: the deepest link)."),
        click.option("--payload-com", metavar="\"X Y Z\"",
                     help="Payload centre of mass in that frame [m] (default 0 0 0)."),
        click.option("--payload-inertia", metavar="\"IXX IYY IZZ [IXY IXZ IYZ]\"",
                     help="Payload inertia about its centre of mass [kg·m²] (default: point)."),
        click.option("--rotors", type=click.Path(dir_okay=False), metavar="FILE",
                     help="TOML side file of rotor inertia and gear ratio per joint."),
        click.option("--no-friction", is_flag=True,
                     help="Ignore URDF <dynamics> damping and friction."),
    ]
    for option in reversed(options):
        function = option(function)
    return function


def wrench_options(frame_required: bool) -> Callable:
    """The end-effector wrench: frame, force, moment, reference."""
    def decorate(function: Callable) -> Callable:
        options = [
            click.option("--frame", required=frame_required, metavar="FRAME",
                         help="Frame the wrench acts at" + ("." if frame_required else
                                                            " (default: the deepest link).")),
            click.option("--force", metavar="\"FX FY FZ\"",
                         help="Force the robot exerts on its environment [N]."),
            click.option("--moment", metavar="\"MX MY MZ\"",
                         help="Moment the robot exerts on its environment [N·m]."),
            click.option("--reference", default="local-world-aligned", show_default=True,
                         type=click.Choice(["world", "local", "local-world-aligned"]),
                         help="Axes (and point) of force and moment."),
        ]
        for option in reversed(options):
            function = option(function)
        return function
    return decorate


def output_options(function: Callable) -> Callable:
    """--format and --output."""
    function = click.option("--output", "-o", type=click.Path(dir_okay=False), metavar="FILE",
                            help="Write the result to FILE (atomically) instead of stdout.")(
        function)
    return click.option("--format", "fmt", default="table", show_default=True,
                        type=click.Choice(["table", "json", "csv", "md"]),
                        help="Output format.")(function)


# ---------------------------------------------------------------- conversions

def _build(robot: str, options: dict[str, Any], *, payload: bool = True) -> Any:
    """Load ROBOT and build its model with the load options."""
    from robodyn import units
    from robodyn.loading import load_description
    from robodyn.model import STANDARD_GRAVITY, Payload, build_model
    from robodyn.rotors import load_armature
    from robodyn.vectors import parse_scalar, parse_vector

    description = load_description(robot)
    gravity = STANDARD_GRAVITY
    if options.get("gravity"):
        gravity = tuple(parse_vector(options["gravity"], units.ACCELERATION, "--gravity", 3))
    load = None
    if payload and options.get("payload"):
        mass = parse_scalar(options["payload"], units.MASS, "--payload")
        if mass < 0:
            raise RobodynError(f"--payload: mass {mass:g} kg is negative")
        com = (0.0, 0.0, 0.0)
        if options.get("payload_com"):
            com = tuple(parse_vector(options["payload_com"], units.LENGTH, "--payload-com", 3))
        load = Payload(mass, options.get("payload_frame"), com,
                       _inertia(options.get("payload_inertia")))
    elif payload and (options.get("payload_frame") or options.get("payload_com")):
        raise click.UsageError("--payload-frame and --payload-com need --payload MASS")
    armature = load_armature(options["rotors"]) if options.get("rotors") else None
    model = build_model(description, gravity=gravity, payload=load, armature=armature)
    if payload:  # the unloaded twin of a payload run would repeat them
        for note in model.notes:
            warn(note)
    return model


def _inertia(text: str | None) -> tuple[tuple[float, ...], ...]:
    """A payload inertia from 3 (principal) or 6 values [kg·m²]."""
    from robodyn import units
    from robodyn.vectors import parse_vector

    if not text:
        return ((0.0,) * 3,) * 3
    values = parse_vector(text, units.INERTIA, "--payload-inertia")
    if len(values) not in (3, 6):
        raise RobodynError("--payload-inertia: expected 3 values (IXX IYY IZZ) or 6 "
                           "(IXX IYY IZZ IXY IXZ IYZ)")
    ixx, iyy, izz, ixy, ixz, iyz = list(values) + [0.0] * (6 - len(values))
    return ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))


def _joint_vector(robot: Any, text: str | None, quantity: str, option: str) -> Any:
    """A per-joint vector from its text, or zeros when not given."""
    import numpy as np

    from robodyn.vectors import parse_joint_vector

    if text is None:
        return np.zeros(len(robot.joints))
    return parse_joint_vector(text, robot.names, robot.prismatic, quantity, option)


def _positions(robot: Any, text: str | None) -> Any:
    """--q as SI positions, warning when they leave the URDF limits."""
    from robodyn.state import outside_limits

    if text is None:
        raise click.UsageError("--q is required")
    q = _joint_vector(robot, text, "q", "--q")
    for message in outside_limits(robot, q):
        warn(message)
    return q


def _wrench(robot: Any, options: dict[str, Any], *, required: bool = False) -> Any:
    """The wrench of --frame/--force/--moment/--reference, or None without force or moment."""
    import numpy as np

    from robodyn import units
    from robodyn.dynamics import Wrench
    from robodyn.model import default_payload_frame
    from robodyn.vectors import parse_vector

    force, moment = options.get("force"), options.get("moment")
    if force is None and moment is None:
        if required:
            raise click.UsageError("give --force and/or --moment")
        if options.get("frame"):
            raise click.UsageError("--frame needs --force and/or --moment")
        return None
    frame = options.get("frame") or default_payload_frame(robot)
    robot.frame_id(frame)  # an unknown frame fails here, listing the links
    return Wrench(
        frame=frame,
        force=np.zeros(3) if force is None else parse_vector(force, units.FORCE, "--force", 3),
        moment=np.zeros(3) if moment is None else parse_vector(moment, units.TORQUE,
                                                                "--moment", 3),
        reference=options["reference"],
    )


def _emit(result: Any, fmt: str, output: str | None) -> None:
    """Render a result to stdout or, atomically, to a file."""
    from robodyn.files import write_text
    from robodyn.render import calculation_renderer

    text = calculation_renderer(fmt)(result)
    if output:
        write_text(output, text)
    else:
        click.echo(text, nl=False)


def _loads(robot: Any, options: dict[str, Any]) -> Any:
    from robodyn.calculations import Loads

    return Loads(wrench=_wrench(robot, options), friction=not options["no_friction"])


def command_options(function: Callable) -> Callable:
    """Pass every option of a command as one dict `options`."""
    @functools.wraps(function)
    def wrapper(**options: Any) -> Any:
        return function(options)
    return wrapper


# ---------------------------------------------------------------- commands

@cli.command()
@robot_argument()
@state_options("q", "qd", "qdd")
@load_options
@wrench_options(frame_required=False)
@click.option("--terms", is_flag=True, help="Show each term: M q̈, C q̇, g, Jᵀ F_ext, τ_f.")
@click.option("--matrices", is_flag=True, help="Also print M(q) and C(q, q̇).")
@click.option("--trajectory", type=click.Path(dir_okay=False), metavar="FILE",
              help="CSV or Parquet of t, q_<joint> [, qd_<joint>, qdd_<joint>].")
@output_options
@command_options
def inverse(options: dict[str, Any]) -> None:
    """Joint torques τ that a state (q, q̇, q̈) requires: inverse dynamics.

    With --trajectory, τ(t) for every row (written to --output, or CSV on stdout) and a
    per-joint summary of peak and RMS torque, speed and power against the URDF limits.

    \b
    Examples:
      robodyn inverse ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --qdd "1 1 1 0 0 0" --terms
      robodyn inverse two_link_arm --q "shoulder=30 deg" --payload "1 kg"
    """
    robot = _build(options["robot"], options)
    if options["trajectory"]:
        return _inverse_trajectory(robot, options)
    from robodyn.calculations import inverse as calculate

    q = _positions(robot, options["q"])
    qd = _joint_vector(robot, options["qd"], "qd", "--qd")
    qdd = _joint_vector(robot, options["qdd"], "qdd", "--qdd")
    result = calculate(robot, q, qd, qdd, _loads(robot, options),
                       terms=options["terms"], matrices=options["matrices"])
    _emit(result, options["fmt"], options["output"])


def _inverse_trajectory(robot: Any, options: dict[str, Any]) -> None:
    """inverse --trajectory: τ(t) to --output (or stdout), summary to stdout (or stderr)."""
    from robodyn.calculations import Loads, inverse_trajectory
    from robodyn.render import calculation_renderer
    from robodyn.state import outside_limits
    from robodyn.trajectory import read_trajectory, torques_csv, write_torques

    clashing = [f"--{name}" for name in ("q", "qd", "qdd", "force", "moment", "frame")
                if options[name]] + [f"--{n}" for n in ("terms", "matrices") if options[n]]
    if clashing:
        raise click.UsageError(f"{clashing[0]} does not go with --trajectory")
    trajectory = read_trajectory(options["trajectory"], robot)
    for message in outside_limits(robot, trajectory.q):
        warn(message)
    loads = Loads(friction=not options["no_friction"])
    count = len(trajectory.t)
    if count >= 50_000 and sys.stderr.isatty():
        from robodyn.render.text import progress

        with progress(count, "inverse dynamics") as advance:
            tau, summary = inverse_trajectory(robot, trajectory, loads, advance)
    else:
        tau, summary = inverse_trajectory(robot, trajectory, loads)
    summary_text = calculation_renderer(options["fmt"])(summary)
    if options["output"]:
        write_torques(options["output"], trajectory.t, robot.names, tau)
        click.echo(summary_text, nl=False)
    else:
        sys.stdout.buffer.write(torques_csv(trajectory.t, robot.names, tau))
        sys.stdout.flush()
        click.echo(summary_text, nl=False, err=True)


@cli.command()
@robot_argument(required=False)
@state_options("q", "qd", "tau")
@load_options
@wrench_options(frame_required=False)
@click.option("--mass-matrix", metavar="\"M11 M12; M21 M22\"",
              help="Hand calculation without a URDF: M, rows separated by ';'.")
@click.option("--bias", metavar="VECTOR", help="With --mass-matrix: c = C(q, q̇) q̇.")
@click.option("--gravity-torque", metavar="VECTOR", help="With --mass-matrix: g(q).")
@click.option("--external-torque", metavar="VECTOR",
              help="With --mass-matrix: τ_ext = Jᵀ F_ext (default 0).")
@output_options
@command_options
def forward(options: dict[str, Any]) -> None:
    """Joint accelerations q̈ that torques τ produce at (q, q̇): forward dynamics.

    Without ROBOT, solves M q̈ = τ − c − g − τ_ext for numbers given by hand.

    \b
    Examples:
      robodyn forward ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --tau "0 10 5 0 0 0"
      robodyn forward --mass-matrix "4 1; 1 2" --bias "0.5 -0.2" \\
          --gravity-torque "12 3" --tau "30 10"
    """
    if options["robot"] is None:
        return _textbook_forward(options)
    if options["mass_matrix"] or options["bias"] or options["gravity_torque"]:
        raise click.UsageError("--mass-matrix, --bias and --gravity-torque are for use "
                               "without ROBOT")
    from robodyn.calculations import forward as calculate

    robot = _build(options["robot"], options)
    if options["tau"] is None:
        raise click.UsageError("--tau is required")
    q = _positions(robot, options["q"])
    qd = _joint_vector(robot, options["qd"], "qd", "--qd")
    tau = _joint_vector(robot, options["tau"], "tau", "--tau")
    _emit(calculate(robot, q, qd, tau, _loads(robot, options)), options["fmt"],
          options["output"])


def _textbook_forward(options: dict[str, Any]) -> None:
    """forward without ROBOT: the hand calculation."""
    from robodyn import units
    from robodyn.calculations import textbook_forward
    from robodyn.vectors import parse_matrix, parse_vector

    needed = ["mass_matrix", "bias", "gravity_torque", "tau"]
    missing = [f"--{n.replace('_', '-')}" for n in needed if options[n] is None]
    if missing:
        raise click.UsageError(f"give ROBOT, or {', '.join(missing)} for a hand calculation")
    def vector(name: str) -> Any:
        text = options[name]
        return None if text is None else parse_vector(text, units.TORQUE,
                                                      f"--{name.replace('_', '-')}")
    result = textbook_forward(parse_matrix(options["mass_matrix"], "--mass-matrix"),
                              vector("bias"), vector("gravity_torque"), vector("tau"),
                              vector("external_torque"))
    _emit(result, options["fmt"], options["output"])


@cli.command()
@robot_argument()
@state_options("q")
@load_options
@wrench_options(frame_required=False)
@output_options
@command_options
def gravity(options: dict[str, Any]) -> None:
    """Holding torques g(q) of a pose; with --payload, with and without it.

    \b
    Example:
      robodyn gravity ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --payload "5 kg"
    """
    from robodyn.calculations import gravity as calculate

    robot = _build(options["robot"], options)
    unloaded = _build(options["robot"], options, payload=False) if options["payload"] else None
    q = _positions(robot, options["q"])
    _emit(calculate(robot, q, _loads(robot, options), unloaded), options["fmt"],
          options["output"])


@cli.command()
@robot_argument()
@state_options("q")
@wrench_options(frame_required=True)
@load_options
@output_options
@command_options
def wrench(options: dict[str, Any]) -> None:
    """Joint torques τ = Jᵀ F that balance a wrench the robot exerts at a frame.

    F is the wrench the robot exerts on its environment (pushing down on a table is a
    force along -z in world axes); the output names the reference used. With --payload,
    τ also carries the payload's weight (the robot's own weight is left out: see gravity).

    \b
    Example:
      robodyn wrench ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --frame tool0 --force "0 0 -50"
    """
    from robodyn.calculations import wrench as calculate

    robot = _build(options["robot"], options)
    unloaded = _build(options["robot"], options, payload=False) if options["payload"] else None
    q = _positions(robot, options["q"])
    _emit(calculate(robot, q, _wrench(robot, options, required=True), unloaded),
          options["fmt"], options["output"])


@cli.command()
@click.argument("robots", nargs=-1, required=True, metavar="ROBOT...")
@click.option("--format", "fmt", default="text", show_default=True,
              type=click.Choice(["text", "json", "github", "sarif", "junit", "md", "html"]),
              help="Report format.")
@click.option("--output", "-o", type=click.Path(dir_okay=False), metavar="FILE",
              help="Write the report to FILE (atomically) instead of stdout.")
@click.option("--fail-on", type=click.Choice(["error", "warning", "never"]),
              help="Exit 1 when a finding is at or above this (default error).")
@click.option("--select", multiple=True, metavar="RULES",
              help="Only these rules: codes, prefixes or families, comma-separated.")
@click.option("--ignore", multiple=True, metavar="RULES", help="Skip these rules.")
@click.option("--samples", type=click.IntRange(1, 100000), help="Configurations sampled (16).")
@click.option("--seed", type=int, help="Seed of the sampled configurations (0).")
@click.option("--integrator", type=click.Choice(["rk4", "euler", "semi-implicit"]),
              help="Integrator of the energy-drift simulation (rk4).")
@click.option("--dt", type=click.FloatRange(min=1e-7, max=1.0), help="Its step [s] (0.001).")
@click.option("--duration", type=click.FloatRange(min=0.0, max=3600.0),
              help="Its length [s] (1).")
@click.option("--lock", multiple=True, metavar="JOINT", help="Hold a joint in the simulation.")
@click.option("--gravity", metavar="\"GX GY GZ\"", help="Gravity [m/s²] (0 0 -9.81).")
@click.option("--payload", metavar="MASS", help="Assess a payload, e.g. \"5 kg\".")
@click.option("--payload-frame", metavar="FRAME", help="Frame carrying the payload.")
@click.option("--payload-com", metavar="\"X Y Z\"", help="Payload centre of mass [m].")
@click.option("--config", "config_path", type=click.Path(dir_okay=False, exists=True),
              help="A pyproject.toml to read [tool.robodyn] from (default: found upward).")
@click.option("--no-config", is_flag=True, help="Ignore any [tool.robodyn] configuration.")
@command_options
def check(options: dict[str, Any]) -> None:
    """Lint URDF mass properties and run engineering diagnostics on the model.

    ROBOT is a .urdf file, a folder (searched for *.urdf) or a bundled robot. A file
    that cannot be read is an error finding and the others are still checked. Exit 0:
    nothing at or above --fail-on; 1: something is; 2: usage error.

    \b
    Example:
      robodyn check ir6 scara --fail-on warning
    """
    from robodyn.checks.runner import check_paths, find_urdfs
    from robodyn.files import write_text
    from robodyn.render import check_renderer

    settings, fail_on = _check_settings(options)
    paths = find_urdfs(options["robots"])
    if len(paths) >= 10 and sys.stderr.isatty():
        from robodyn.render.text import progress

        with progress(len(paths), "checking") as advance:
            report = check_paths(paths, settings, advance)
    else:
        report = check_paths(paths, settings)
    text = check_renderer(options["fmt"])(report, fail_on)
    if options["output"]:
        write_text(options["output"], text)
    else:
        click.echo(text, nl=False)
    sys.exit(report.exit_code(fail_on))


def _codes(values: tuple[str, ...], option: str) -> set[str]:
    """Rule codes from --select/--ignore values (comma-separated codes or families)."""
    from robodyn.checks.rules import expand

    names = [part for value in values for part in value.split(",") if part.strip()]
    try:
        return expand(names)
    except ValueError as exc:
        raise click.BadParameter(f"no rule or family '{exc}'", param_hint=option) from None


def _check_settings(options: dict[str, Any]) -> tuple[Any, str]:
    """CheckOptions from [tool.robodyn] overridden by the command line, and --fail-on."""
    from pathlib import Path

    from robodyn import units
    from robodyn.checks.config import find_pyproject, load_config
    from robodyn.checks.options import CheckOptions
    from robodyn.model import Payload
    from robodyn.vectors import parse_scalar, parse_vector

    settings: dict[str, Any] = {}
    if not options["no_config"]:
        found = (Path(options["config_path"]) if options["config_path"]
                 else find_pyproject(Path.cwd()))
        if found is not None:
            settings = load_config(found)
    fail_on = options["fail_on"] or settings.pop("fail_on", "error")
    settings.pop("fail_on", None)
    if fail_on not in ("error", "warning", "never"):
        raise RobodynError(f"[tool.robodyn] fail-on = '{fail_on}': use error, warning or never")
    for name in ("samples", "seed", "integrator", "dt", "duration"):
        if options[name] is not None:
            settings[name] = options[name]
    if options["select"]:
        settings["select"] = _codes(options["select"], "--select")
    if options["ignore"]:
        settings["ignore"] = set(settings.get("ignore", set())) | _codes(options["ignore"],
                                                                        "--ignore")
    if options["lock"]:
        settings["lock"] = [j for value in options["lock"] for j in value.split(",")]
    if "density_min" in settings or "density_max" in settings:
        low, high = CheckOptions().density_range
        settings["density_range"] = (settings.pop("density_min", low),
                                     settings.pop("density_max", high))
    if options["gravity"]:
        settings["gravity"] = tuple(parse_vector(options["gravity"], units.ACCELERATION,
                                                 "--gravity", 3))
    if options["payload"]:
        com = (tuple(parse_vector(options["payload_com"], units.LENGTH, "--payload-com", 3))
               if options["payload_com"] else (0.0, 0.0, 0.0))
        settings["payload"] = Payload(parse_scalar(options["payload"], units.MASS, "--payload"),
                                      options["payload_frame"], com)
    elif options["payload_frame"] or options["payload_com"]:
        raise click.UsageError("--payload-frame and --payload-com need --payload MASS")
    for name in ("select", "ignore", "lock"):
        if name in settings:
            settings[name] = (tuple(settings[name]) if name == "lock"
                              else frozenset(settings[name]))
    return CheckOptions(**settings), fail_on


def main() -> None:
    """The console script's entry point."""
    cli(prog_name="robodyn")
