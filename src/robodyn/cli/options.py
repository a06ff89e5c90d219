"""Options shared by the commands, each defined once as a decorator.

Each decorator adds its click options and hands their values on to the command as one
frozen record of `calc.options` (as black passes its `Mode`): `robot_argument` gives
`robot` and `sources` (SourceOptions), `state_options` `state` (StateOptions),
`load_options` `load`, `wrench_options` `wrench`, `body_options` `base`, `contacts` and
`stance`, `output_options` `output` (inverse's `trajectory_options`, in cli/motion.py,
`run`: a RunReadingOptions).
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import click

from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    OutputOptions,
    SourceOptions,
    StanceOptions,
    StateOptions,
    WrenchOptions,
)
from robodyn.cli.completion import (
    complete_contact,
    complete_frame,
    complete_joint,
    complete_joint_values,
    complete_robot,
)

STATE_HELP = {
    "q": "Joint positions: one per joint [rad|m] in `robodyn joints` order, or name=value "
         "pairs.",
    "qd": "Joint velocities [rad/s|m/s] (default 0).",
    "qdd": "Joint accelerations [rad/s²|m/s²] (default 0).",
    "tau": "Applied joint torques [N·m|N].",
}
CALCULATION_FORMATS = ("table", "json", "csv", "md")

# click's parameter types hold no state, so every option shares one of each: making one
# asks gettext for its name (~0.1 ms of a one-off run's start-up each).
FILE = click.Path()  # a folder is refused by the reader, as an input error (exit 3)
FILE_OR_DASH = click.Path(allow_dash=True)
PATH_OR_DASH = click.Path(allow_dash=True)


def _stack(function: Callable, options: list[Callable]) -> Callable:
    for option in reversed(options):
        function = option(function)
    return function


def gather(into: str, make: Callable[..., object], names: tuple[str, ...]) -> Callable:
    """A decorator: the command's parameters `names` (None where the command has no such
    option) handed on as one record, `make(**those)`, under the keyword `into`."""
    def decorate(function: Callable) -> Callable:
        @functools.wraps(function)
        def wrapper(*args: object, **params: object) -> object:
            record = make(**{name: params.pop(name, None) for name in names})
            return function(*args, **params, **{into: record})
        return wrapper
    return decorate


def robot_argument(required: bool = True) -> Callable:
    """ROBOT (a .urdf or .urdf.xacro path, or a bundled robot's name) and the options
    of its sources: --xacro-arg, --package-path."""
    def decorate(function: Callable) -> Callable:
        function = source_options(function)
        return click.argument("robot", required=required,
                              metavar="ROBOT" if required else "[ROBOT]",
                              shell_complete=complete_robot)(function)
    return decorate


def _pairs(separator: str, shape: str) -> Callable:
    """A click callback: NAME<separator>VALUE strings into a {NAME: VALUE} dict."""
    def parse(ctx: click.Context, param: click.Parameter, values: tuple[str, ...]) -> dict:
        pairs: dict[str, str] = {}
        for value in values:
            name, found, rest = value.partition(separator)
            if not found or not name.strip() or (separator == "=" and not rest):
                raise click.BadParameter(f"'{value}': expected {shape}")
            pairs[name.strip()] = rest
        return pairs
    return parse


def source_options(function: Callable) -> Callable:
    """--xacro-arg NAME:=VALUE and --package-path NAME=DIR, both repeatable: `sources`."""
    function = gather("sources", lambda xacro_args, package_paths: SourceOptions(
        xacro_args or {}, package_paths or {}), ("xacro_args", "package_paths"))(function)
    return _stack(function, [
        click.option("--xacro-arg", "xacro_args", multiple=True, metavar="NAME:=VALUE",
                     callback=_pairs(":=", "NAME:=VALUE"),
                     help="A xacro argument (<xacro:arg>) for .xacro input; repeatable."),
        click.option("--package-path", "package_paths", multiple=True, metavar="NAME=DIR",
                     callback=_pairs("=", "NAME=DIR"),
                     help="Where ROS package NAME is ($(find NAME), package://NAME/…); "
                          "repeatable; ROS_PACKAGE_PATH is searched too."),
    ])


def state_options(*names: str) -> Callable:
    """--q, --qd, --qdd, --tau as asked: per-joint vectors with optional units; with
    --state (`state_option`), one `state` (StateOptions)."""
    def decorate(function: Callable) -> Callable:
        function = gather("state", StateOptions, ("q", "qd", "qdd", "tau", "state"))(function)
        return _stack(function, [click.option(f"--{name}", name, metavar="VECTOR",
                                              help=STATE_HELP[name],
                                              shell_complete=complete_joint_values)
                                 for name in names])
    return decorate


def state_option(function: Callable) -> Callable:
    """--state FILE|-: q, q̇ and the effort from a joint state (ros2 topic echo, JSON)."""
    return click.option(
        "--state", type=FILE_OR_DASH, metavar="FILE|-",
        help="Take q (and q̇, and the effort as the measured or applied τ) from a joint "
             "state: `ros2 topic echo` YAML, JSON, or a {joint: value} map; - reads the "
             "first one on stdin.")(function)


def lock_option(help_text: str, metavar: str = "JOINT") -> Callable:
    """--lock: joints held still (repeatable, comma-separated), completed from the
    robot's joints: check's simulation and a run's inverse dynamics share it."""
    return click.option("--lock", multiple=True, metavar=metavar,
                        shell_complete=complete_joint, help=help_text)


def lock_items(values: tuple[str, ...] | list[str]) -> dict[str, str | None]:
    """--lock values ("a,b=10 mm", repeated) as {joint: value as written, or None}."""
    items: dict[str, str | None] = {}
    for value in values:
        for part in filter(None, (p.strip() for p in value.split(","))):
            name, equals, given = part.partition("=")
            if name.strip() in items:
                raise click.BadParameter(f"joint '{name.strip()}' is given twice",
                                         param_hint="--lock")
            items[name.strip()] = given.strip() if equals else None
    return items


def _load(gravity: str | None, payload: str | None, payload_frame: str | None,
          payload_com: str | None, payload_inertia: str | None, rotors: str | None,
          no_friction: bool | None) -> LoadOptions:
    return LoadOptions(gravity, payload, payload_frame, payload_com, payload_inertia,
                       rotors, friction=not no_friction)


LOAD_NAMES = ("gravity", "payload", "payload_frame", "payload_com", "payload_inertia",
              "rotors", "no_friction")


def load_options(function: Callable) -> Callable:
    """Gravity, payload, rotor inertia and friction options: `load` (LoadOptions)."""
    function = gather("load", _load, LOAD_NAMES)(function)
    return _stack(function, [
        click.option("--gravity", metavar="\"GX GY GZ\"",
                     help="Gravity in the world frame [m/s²] (default \"0 0 -9.81\")."),
        click.option("--payload", metavar="MASS", help="Payload mass, e.g. \"2 kg\"."),
        click.option("--payload-frame", metavar="FRAME", shell_complete=complete_frame,
                     help="Frame carrying the payload (default: the tool flange, if the "
                          "robot has one end effector)."),
        click.option("--payload-com", metavar="\"X Y Z\"",
                     help="Payload centre of mass in that frame [m] (default 0 0 0)."),
        click.option("--payload-inertia", metavar="\"IXX IYY IZZ [IXY IXZ IYZ]\"",
                     help="Payload inertia about its centre of mass [kg·m²] (default: point)."),
        click.option("--rotors", type=FILE, metavar="FILE",
                     help="TOML side file of rotor inertia and gear ratio per joint."),
        click.option("--no-friction", is_flag=True,
                     help="Ignore URDF <dynamics> damping and friction."),
    ])


def wrench_options(frame_required: bool, reference: str = "--reference") -> Callable:
    """The end-effector wrench: frame, force, moment, and the option naming its axes
    (`--reference`, or another name where --reference means something else): `wrench`
    (WrenchOptions)."""
    name = reference.removeprefix("--").replace("-", "_")

    def make(frame: str | None, force: str | None, moment: str | None,
             **axes: str | None) -> WrenchOptions:
        return WrenchOptions(frame, force, moment, axes[name] or "local-world-aligned")

    def decorate(function: Callable) -> Callable:
        function = gather("wrench", make, ("frame", "force", "moment", name))(function)
        return _stack(function, [
            click.option("--frame", required=frame_required, metavar="FRAME",
                         shell_complete=complete_frame,
                         help="Frame the wrench acts at" + ("." if frame_required else
                                                            " (default: the tool flange).")),
            click.option("--force", metavar="\"FX FY FZ\"",
                         help="Force the robot exerts on its environment [N]."),
            click.option("--moment", metavar="\"MX MY MZ\"",
                         help="Moment the robot exerts on its environment [N·m]."),
            click.option(reference, name,
                         default="local-world-aligned", show_default=True,
                         type=click.Choice(["world", "local", "local-world-aligned"]),
                         help="Axes (and point) of force and moment."),
        ])
    return decorate


def output_record(function: Callable) -> Callable:
    """--format, --output and (where the command has it) --summary as one `output`
    (OutputOptions)."""
    return gather("output", OutputOptions, ("fmt", "output", "summary"))(function)


def output_options(function: Callable) -> Callable:
    """--format and --output (the format follows the suffix unless given): `output`."""
    function = output_record(function)
    return _stack(function, [
        click.option("--format", "fmt", type=click.Choice(CALCULATION_FORMATS),
                     help="Output format (default: from --output's suffix, else table)."),
        click.option("--output", "-o", type=FILE_OR_DASH,
                     metavar="FILE", help="Write the result to FILE (atomically); - is "
                                          "stdout."),
    ])


# How a bag's or stream's samples are read: inverse --trajectory, report, identify
TOPIC = click.option("--topic", metavar="TOPIC",
                     help="With a bag: the sensor_msgs/JointState topic (default: the bag's "
                          "only one).")
TIME_SOURCE = click.option("--time-source", type=click.Choice(["auto", "header", "receive"]),
                           help="With a bag or stream: header stamps, or the receive times "
                                "(default auto: stamps, or receive times when all are 0).")

CONTACT_NORMAL = click.option(
    "--contact-normal", metavar="\"NX NY NZ\"|frame",
    help="The ground's normal the friction cones are about, world axes (default 0 0 1), "
         "or 'frame' for each contact frame's z axis; FRAME@NX,NY,NZ sets one contact's.")


def gather_body(function: Callable) -> Callable:
    """--base … --stance as `base` (BaseOptions), `contacts` (ContactOptions, each given
    --contact-normal unless it names its own) and `stance` (StanceOptions)."""
    function = gather("stance", StanceOptions, ("srdf", "stance"))(function)
    function = gather("contacts", ContactOptions.of,
                      ("contacts", "contact_normal", "friction_coefficient"))(function)
    return gather("base", BaseOptions, ("base", "base_pose", "base_twist",
                                        "base_acc"))(function)


def body_options(twist: bool = False, acceleration: bool = False,
                 contacts: bool = True, stance: bool = True, q: str = "--q") -> Callable:
    """A floating base (its pose, twist, acceleration), contacts, and an SRDF stance (over
    which `q`, the command's joint positions, and --base-pose win): `base`, `contacts`,
    `stance` (`gather_body`)."""
    def decorate(function: Callable) -> Callable:
        function = gather_body(function)
        options = [
            click.option("--base", type=click.Choice(["fixed", "floating"]),
                         help="fixed: the root link welded to the world (default); "
                              "floating: a free body, whose wrench is an output."),
            click.option("--base-pose", metavar="\"X Y Z ROLL PITCH YAW\"",
                         help="Floating base pose in the world [m, rad] (or 7 values with a "
                              "quaternion qx qy qz qw)."),
        ]
        if twist:
            options.append(click.option("--base-twist", metavar="\"VX VY VZ WX WY WZ\"",
                                        help="Floating base velocity, world axes "
                                             "[m/s, rad/s]."))
        if acceleration:
            options.append(click.option("--base-acc", metavar="\"AX AY AZ ΑX ΑY ΑZ\"",
                                        help="Floating base acceleration, world axes "
                                             "[m/s², rad/s²]."))
        if contacts:
            options += [
                click.option("--contact", "contacts", multiple=True,
                             metavar="FRAME[:point|:6d][@N]", shell_complete=complete_contact,
                             help="A frame the environment holds (repeatable): a foot, a "
                                  "wheel, a sole (6d), a hand on a wall; @NX,NY,NZ or @frame: "
                                  "its ground normal (default: --contact-normal)."),
                click.option("--friction-coefficient", type=click.FloatRange(min=0.0),
                             default=0.5, show_default=True,
                             help="μ the contacts' friction ratios are judged against."),
                CONTACT_NORMAL,
            ]
        options += [] if not stance else [
            click.option("--srdf", type=FILE, metavar="FILE",
                         help="An SRDF whose --stance gives the joint positions and base "
                              f"pose ({q} and --base-pose override it)."),
            click.option("--stance", metavar="NAME",
                         help="A <group_state> of --srdf (default: its first)."),
        ]
        return _stack(function, options)
    return decorate
