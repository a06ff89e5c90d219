"""A robot loaded with its loads: `load` (also `robodyn.load`) and the payload it carries."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from robodyn.calc.options import LoadOptions, SourceOptions
from robodyn.calc.robot import Loads, Robot
from robodyn.description.load import load_description
from robodyn.description.packages import Sources
from robodyn.errors import InputError
from robodyn.files import path_text
from robodyn.model import STANDARD_GRAVITY, Payload, RobotModel, build_model
from robodyn.values import units
from robodyn.values.coerce import Value, as_scalar, as_vector

FEET = ("foot", "feet", "sole", "toe", "wheel", "contact", "ankle")


def load(robot: str, *, gravity: Value | None = None, payload: str | float | None = None,
         payload_frame: str | None = None, payload_com: Value | None = None,
         payload_inertia: Value | None = None, rotors: str | dict[str, float] | None = None,
         friction: bool = True, mimic: bool = True, base: str = "fixed",
         xacro_args: Mapping[str, str] | None = None,
         package_paths: Mapping[str, str] | None = None,
         options: LoadOptions | None = None, sources: SourceOptions | None = None) -> Robot:
    """Load a URDF or xacro file (or a bundled robot by name) with its loads.

    Args:
        robot: a .urdf or .urdf.xacro path, or a bundled robot ("pendulum",
            "two_link_arm", "ir6", "scara").
        gravity: the gravity vector [m/s²] (default 0 0 −9.81).
        payload: the payload mass ("2 kg", or kg); None for none.
        payload_frame: the frame carrying it (default: the robot's one end effector).
        payload_com: its centre of mass in that frame [m].
        payload_inertia: its inertia about its centre of mass [kg·m²]: 3 principal
            values (frame axes) or 6 (ixx iyy izz ixy ixz iyz); default a point mass.
        rotors: a TOML side file of rotor inertia (and damping, friction) per joint, or
            {joint: armature}.
        friction: apply the URDF's <dynamics> damping and friction.
        mimic: couple mimic joints to the joints they follow (False: every joint free).
        base: "fixed" (the root link welded to the world) or "floating" (a free body: its
            pose, twist and acceleration are inputs, the wrench it needs an output).
        xacro_args: `<xacro:arg>` values of a xacro file, by name.
        package_paths: ROS package name → its folder, for `$(find …)` and
            `package://…` (ROS_PACKAGE_PATH is searched too).
        options: gravity … friction as one `LoadOptions` (as the command line gathers
            them), instead of those arguments.
        sources: xacro_args and package_paths as one `SourceOptions`, instead.

    Raises:
        InputError: an unreadable or invalid URDF, or a bad value.
        ModelError: a URDF that gives no usable model.
        TypeError: `options` or `sources` with the arguments they stand for.
    """
    robot, rotors = path_text(robot), path_text(rotors)
    if options is not None:
        if (gravity, payload, payload_frame, payload_com, payload_inertia, rotors,
                friction) != (None, None, None, None, None, None, True):
            raise TypeError("load: give options= or gravity … friction, not both")
        gravity, payload, payload_frame = options.gravity, options.payload, options.payload_frame
        payload_com, payload_inertia = options.payload_com, options.payload_inertia
        rotors, friction = options.rotors, options.friction
    if sources is not None:
        if xacro_args is not None or package_paths is not None:
            raise TypeError("load: give sources= or xacro_args and package_paths, not both")
        xacro_args, package_paths = sources.xacro_args, sources.package_paths
    description = load_description(robot, sources=Sources.of(xacro_args, package_paths))
    armature: dict[str, float] = {}
    joint_friction: dict[str, dict[str, float]] = {}
    if isinstance(rotors, str):
        from robodyn.values.rotors import load_rotors  # dispatch point: TOML, only for a file

        armature, joint_friction = load_rotors(rotors)
    elif rotors is not None:
        armature = _armature_map(rotors)
    spec = Loads(
        gravity=STANDARD_GRAVITY if gravity is None else tuple(
            as_vector(gravity, units.ACCELERATION, "gravity", 3)),
        payload=make_payload(payload, payload_frame, payload_com, payload_inertia),
        rotors=rotors if isinstance(rotors, str) else None,
        armature=armature,
        friction=friction,
        joint_friction=joint_friction,
    )
    model = build_model(description, gravity=spec.gravity, payload=spec.payload,
                        armature=spec.armature, mimic=mimic, base=base,
                        friction=joint_friction)
    hint = mobile_hint(model)
    if hint is not None:
        model.notes.append(hint)
    return Robot(model, spec, mimic, source=robot)


def _armature_map(rotors: object) -> dict[str, float]:
    """The API's {joint: armature} map checked as a rotor file's values are: each a number
    [kg·m²] (SI; [kg] for a prismatic joint) or a text with a unit, finite and ≥ 0.

    Raises:
        InputError: not a map, or a value that is not an armature.
    """
    if not isinstance(rotors, Mapping):
        raise InputError(f"--rotors: expected a rotor file's path or a {{joint: armature}} "
                         f"map, got {type(rotors).__name__}")
    armature: dict[str, float] = {}
    for name, value in rotors.items():
        what = f"--rotors of joint '{name}'"
        number = as_scalar(value, units.INERTIA, what)
        if number < 0:
            raise InputError(f"{what}: armature {number:g} kg·m² is negative",
                             "a rotor's inertia reflected through its gear is ≥ 0")
        armature[str(name)] = number
    return armature


def make_payload(mass: str | float | None, frame: str | None = None, com: Value | None = None,
                 inertia: Value | None = None) -> Payload | None:
    """A Payload from the API's arguments (mass [kg], frame, CoM [m], inertia [kg·m²]:
    text with units or SI numbers), or None without a mass.

    Raises:
        InputError: a frame, CoM or inertia without a mass, a negative mass, an
            inertia that is not a rigid body's.
    """
    if mass is None:
        if frame is not None or com is not None or inertia is not None:
            raise InputError("payload_frame, payload_com and payload_inertia need a payload mass",
                             "give --payload MASS")
        return None
    value = as_scalar(mass, units.MASS, "--payload")
    if value < 0:
        raise InputError(f"--payload: mass {value:g} kg is negative")
    centre = (0.0, 0.0, 0.0) if com is None else tuple(
        as_vector(com, units.LENGTH, "--payload-com", 3))
    return Payload(value, frame, centre, _inertia(inertia))


def _inertia(value: Value | None) -> tuple[tuple[float, ...], ...]:
    """A payload inertia from 3 (principal) or 6 values [kg·m²], checked to be physical."""
    if value is None:
        return ((0.0,) * 3,) * 3
    values = as_vector(value, units.INERTIA, "--payload-inertia")
    if len(values) not in (3, 6):
        raise InputError("--payload-inertia: expected 3 values (IXX IYY IZZ) or 6 "
                         "(IXX IYY IZZ IXY IXZ IYZ)")
    ixx, iyy, izz, ixy, ixz, iyz = list(values) + [0.0] * (6 - len(values))
    tensor = ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))
    moments = np.linalg.eigvalsh(np.array(tensor))
    if moments[0] < -1e-12 * max(abs(moments).max(), 1e-300) or (
            moments[0] + moments[1] < moments[2] * (1 - 1e-9)):
        shown = ", ".join(f"{m:.4g}" for m in moments)
        raise InputError(f"--payload-inertia: principal moments {shown} kg·m² are not those "
                         "of a rigid body (each ≥ 0, J1 + J2 ≥ J3)")
    return tensor


def mobile_hint(robot: RobotModel, advice: str | None = None) -> str | None:
    """For a fixed-base model of a robot that looks legged or wheeled, the note to give:
    what was computed, then `advice` (default: the --base floating and --contact options
    for the robot on its feet)."""
    description = robot.description
    if robot.floating or description.root == "world":
        return None
    if not any(word in link.name.lower() for link in description.links for word in FEET):
        return None  # the feet below are links named so: an arm is done without the search
    # dispatch point: the end-effector search only for a robot with links named as feet
    from robodyn.description.end_effector import tool_candidates

    feet = [name for name in tool_candidates(description)
            if any(word in name.lower() for word in FEET)]
    named = [link.name for link in description.links
             if any(word in link.name.lower() for word in ("foot", "sole", "wheel"))
             and link.name not in [j.parent for j in description.joints]]
    feet = sorted(set(feet) | set(named))
    if len(feet) < 2:
        return None
    kind = ":6d" if len(feet) == 2 else ""  # two point feet cannot balance a roll
    options = " ".join(f"--contact {name}{kind}" for name in feet[:6])
    advice = advice or f"for it standing on its feet give --base floating {options}"
    return (f"robot '{description.name}' looks legged or wheeled (feet {', '.join(feet[:6])})"
            f": computed with its root link '{description.root}' fixed to the world; {advice}")
