"""The options of a calculation as frozen records, as the command line gathers them.

Each record is one group of `robodyn` options (their values as the user typed them:
text with units, or SI numbers); the CLI's decorators build them and the commands pass
them on, and the API takes them too (`robodyn.load(..., options=LoadOptions(...))`).
They hold no Pinocchio object and import nothing but the standard library, so the
command line can build them before it imports numpy. These are the options of a
calculation (what every one-off command builds); `calc.run_options` has how a recorded
run is read, `calc.check_settings` check's and report's settings.

Each record gets only the dataclass methods something uses, as creating each method costs
start-up time (Python 3.11 compiles it; benchmarks/startup.py): all are frozen; those the
tests compare by value (state, load, contacts, output) get __eq__ and __hash__, the others
(sources, wrench, base, stance) are compared by identity, as nothing compares them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

FRICTION_COEFFICIENT = 0.5  # μ of the contacts, unless given: a conservative default
WRENCH_REFERENCES = ("world", "local", "local-world-aligned")


@dataclass(frozen=True, eq=False)
class SourceOptions:
    """Where a robot file's sources come from (--xacro-arg, --package-path).

    Attributes:
        xacro_args: `<xacro:arg>` values of a xacro file, by name.
        package_paths: ROS package name → its folder, for `$(find …)` and `package://…`.
    """

    xacro_args: Mapping[str, str] = field(default_factory=dict)
    package_paths: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class LoadOptions:
    """What the robot carries and how it moves: gravity, payload, rotors, friction.

    Attributes:
        gravity: the gravity vector in the world frame [m/s²] ("0 0 -9.81" by default).
        payload: the payload mass ("2 kg", or [kg]); None for none.
        payload_frame: the frame carrying it (default: the robot's one end effector).
        payload_com: its centre of mass in that frame [m].
        payload_inertia: its inertia about its centre of mass [kg·m²] (3 or 6 values).
        rotors: a TOML side file of rotor inertia and gear ratio per joint.
        friction: apply the URDF's <dynamics> damping and friction (--no-friction: off).
    """

    gravity: str | None = None
    payload: str | None = None
    payload_frame: str | None = None
    payload_com: str | None = None
    payload_inertia: str | None = None
    rotors: str | None = None
    friction: bool = True

    def payload_details_without_mass(self) -> bool:
        """Whether a payload's frame, CoM or inertia is given without its mass."""
        return bool(self.payload_frame or self.payload_com
                    or self.payload_inertia) and not self.payload


@dataclass(frozen=True)
class StateOptions:
    """A state of the joints: --q, --qd, --qdd, --tau and --state.

    Attributes:
        q: joint positions [rad|m], one per joint in `robodyn joints` order or name=value.
        qd: joint velocities [rad/s|m/s] (default 0).
        qdd: joint accelerations [rad/s²|m/s²] (default 0).
        tau: applied joint torques [N·m|N].
        state: a joint-state file (`ros2 topic echo` YAML, JSON, {joint: value}) or "-"
            for stdin, giving q (and q̇, and the effort) instead.
    """

    q: str | None = None
    qd: str | None = None
    qdd: str | None = None
    tau: str | None = None
    state: str | None = None


@dataclass(frozen=True, eq=False)
class WrenchOptions:
    """A wrench the robot exerts on its environment at a frame.

    Attributes:
        frame: the frame it acts at (default: the tool flange).
        force: the force [N], "FX FY FZ".
        moment: the moment [N·m], "MX MY MZ".
        reference: the axes (and point) of force and moment: "world", "local" or
            "local-world-aligned".
    """

    frame: str | None = None
    force: str | None = None
    moment: str | None = None
    reference: str = "local-world-aligned"


@dataclass(frozen=True, eq=False)
class BaseOptions:
    """A floating base: whether the root is free, its pose, twist and acceleration.

    Attributes:
        base: "fixed" (the root link welded to the world) or "floating"; None: the
            command's default (fixed).
        base_pose: the pose in the world "X Y Z ROLL PITCH YAW" [m, rad] (or 7 values
            with a quaternion).
        base_twist: its velocity, world axes "VX VY VZ WX WY WZ" [m/s, rad/s].
        base_acc: its acceleration, world axes [m/s², rad/s²].
    """

    base: str | None = None
    base_pose: str | None = None
    base_twist: str | None = None
    base_acc: str | None = None


@dataclass(frozen=True)
class ContactOptions:
    """Frames the environment holds, and the friction they are judged against.

    Attributes:
        contacts: each "FRAME[:point|:6d][@NX,NY,NZ|@frame]", its ground normal
            (world axes, unitless) already given from --contact-normal where it names
            none.
        friction_coefficient: μ, the friction ratio the contacts are judged against
            (unitless); None: the command's default (0.5).
    """

    contacts: tuple[str, ...] = ()
    friction_coefficient: float | None = None

    @classmethod
    def of(cls, contacts: tuple[str, ...] | list[str] | None, contact_normal: str | None,
           friction_coefficient: float | None = None) -> ContactOptions:
        """The contacts, each given `contact_normal` ("NX NY NZ" or "frame") unless it
        names its own (@…)."""
        texts = list(contacts or ())
        if contact_normal:
            from robodyn.dynamics.contacts import parse_normal  # only with a normal

            parse_normal(contact_normal, "--contact-normal")  # named as its own option
            suffix = "@" + ",".join(contact_normal.replace(",", " ").split())
            texts = [text if "@" in text else text + suffix for text in texts]
        return cls(tuple(texts), friction_coefficient)

    @property
    def mu(self) -> float:
        """μ as given, else the default 0.5."""
        return (FRICTION_COEFFICIENT if self.friction_coefficient is None
                else self.friction_coefficient)


@dataclass(frozen=True, eq=False)
class StanceOptions:
    """A named stance of an SRDF (`<group_state>`): joint positions and a base pose.

    Attributes:
        srdf: the SRDF file.
        stance: the `<group_state>`'s name (default: the file's first).
    """

    srdf: str | None = None
    stance: str | None = None


@dataclass(frozen=True)
class OutputOptions:
    """Where a command's result goes, and in which format.

    Attributes:
        fmt: the format ("table", "json", "csv", "md"…; default: from the suffix).
        output: the file written (atomically); "-" or None: stdout.
        summary: a run's summary file, where the run itself goes to `output`.
    """

    fmt: str | None = None
    output: str | None = None
    summary: str | None = None
