"""The API's `Robot.simulate`: user values into a controller, a plant and a run.

Values are text with units, SI numbers or {joint: value} maps, as everywhere in the API.
The run starts at t = 0, or at the reference's first time; a reference's first row is
the default start state. The summary is a `Result` whose `run` holds the time series.
A floating robot's state includes its base (`dynamics.simulation.floating_plant`), its controllers
are the whole-body ones (`dynamics.simulation.whole_body`), and with contacts their forces are
recorded and summarised (`dynamics.simulation.floating_summary`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import numpy.typing as npt

from robodyn.calc.floating import base_state, contact_list
from robodyn.dynamics.base import configuration, full_velocity
from robodyn.dynamics.contacts import constrained_forward, contact_motion
from robodyn.dynamics.forward import forward_dynamics
from robodyn.dynamics.simulation import whole_body
from robodyn.dynamics.simulation.controllers import (
    CONTROLLERS,
    GAIN_KINDS,
    ComputedTorque,
    Controller,
    Gains,
    GravityCompensation,
    NoTorque,
    PDGravity,
    critical_damping,
    linearised,
)
from robodyn.dynamics.simulation.floating_plant import FloatingPlant
from robodyn.dynamics.simulation.floating_summary import describe_run
from robodyn.dynamics.simulation.integrators import INTEGRATORS
from robodyn.dynamics.simulation.loop import MAX_STEPS, Plant, simulate
from robodyn.dynamics.simulation.references import Reference, Target
from robodyn.dynamics.simulation.summary import summarise
from robodyn.dynamics.simulation.whole_body import require_contacts
from robodyn.dynamics.wrench import Wrench
from robodyn.errors import InputError, ModelError, NameNotFound, OptionError
from robodyn.files import check_output
from robodyn.results import Result
from robodyn.runs.run_file import check_run_names, check_run_path, write_run
from robodyn.runs.tables import read_chunks, read_layout
from robodyn.values import units
from robodyn.values.coerce import Value, as_scalar
from robodyn.values.vectors import Item, parse_items

if TYPE_CHECKING:
    from robodyn.calc.robot_like import RobotLike
    from robodyn.dynamics.base import BaseState
    from robodyn.dynamics.contacts import Contact

MAX_DURATION = 3600.0  # [s]
DT_RANGE = (1e-7, 1.0)  # [s]


class Body(NamedTuple):
    """A floating robot's start and contacts, as the API takes them.

    Attributes:
        pose: the base's start pose ("x y z roll pitch yaw" or x y z qx qy qz qw).
        twist: its start velocity, world axes [m/s, rad/s].
        contacts: frames held where they are at t = 0 ("FRAME[:point|:6d]").
        friction_coefficient: μ the contacts' friction ratios are judged against.
    """

    pose: Value | None = None
    twist: Value | None = None
    contacts: Sequence[str | Contact] | None = None
    friction_coefficient: float = 0.5


FIXED = Body()  # nothing given: a fixed base, or a floating one at rest at the origin


def run_simulation(robot: RobotLike, q0: Value | None, qd0: Value | None, *,
                   duration: Value | None, dt: Value, controller: str,
                   target: Value | None, kp: Value | None, kd: Value | None,
                   reference: str | Mapping[str, npt.ArrayLike] | None, integrator: str,
                   saturate: bool, wrench: Wrench | None, output: str | None,
                   inputs: tuple[str, ...] | list[str],
                   on_progress: Callable[[int, int], None] | None,
                   body: Body = FIXED) -> Result:
    """Simulate, summarise and (with `output`) write the run: see `Robot.simulate`."""

    _choose(controller, CONTROLLERS, "--controller")
    _choose(integrator, INTEGRATORS, "--integrator")
    base = base_state(robot.model, body.pose, body.twist)
    contacts = contact_list(robot.model, body.contacts)
    if base is not None:
        require_contacts(controller, contacts)
    if contacts and robot.model.coupled:
        raise ModelError(f"{robot.model.description.path}: the constrained dynamics of "
                         "contacts do not yet handle mimic joints, so this robot cannot be "
                         "simulated on its contacts", "simulate it without --contact (it "
                         "falls freely), or without the <mimic> tags")
    notes: list[str] = []
    path = reference if isinstance(reference, str) else None
    aim_reference = None if reference is None else _reference(robot, reference, notes)
    q_start, qd_start = _start(robot, q0, qd0, aim_reference)
    start = 0.0 if aim_reference is None else aim_reference.start
    dt_value, steps = _steps(robot, duration, dt, aim_reference, notes)
    protected = [robot.model.description.path, *inputs] + ([path] if path else [])
    if output is not None:
        check_run_path(output)
        check_run_names([f"q_{name}" for name in robot.joints])
        if output != "-":
            check_output(output, protected)
    aim = _aim(robot, controller, target, aim_reference)
    gains = _gains(robot, controller, kp, kd, aim, start, notes)
    forward_dynamics(robot.model, q_start, qd_start, np.zeros(len(q_start)),
                     friction=False)  # a singular mass matrix fails here, naming joints
    moving: list[str] = []  # warnings: contacts the start state moves
    if base is None:
        plant: Plant | FloatingPlant = Plant(robot.model, robot.loads.friction, wrench)
        law = _controller(robot, controller, q_start, aim, gains, wrench)
        state = q_start, qd_start
    else:
        if contacts:
            _require_holdable(robot, q_start, qd_start, base, contacts)
            moving = _moving_at_start(robot, q_start, qd_start, base, contacts)
        plant = FloatingPlant(robot.model, robot.loads.friction, wrench, contacts)
        law = _whole_body(plant, robot, controller, q_start, aim, gains, wrench)
        state = FloatingPlant.start(base.pose, base.twist, q_start, qd_start)
        if _dissipates(robot):
            notes.append("Coulomb friction of a floating robot uses sign(q̇), joints slower "
                         "than 1e-9 rad/s at rest (no stiction model)")
    run = simulate(plant, law, *state, dt=dt_value, steps=steps, integrator=integrator,
                   start=start, saturate=saturate, on_progress=on_progress)
    linear = None
    if gains is not None and aim is not None:
        linear = linearised(robot.model, controller, aim.at(start)[0], gains,
                            robot.loads.friction)
    conservative = controller == "none" and wrench is None and not _dissipates(robot)
    result = summarise(run, linear, conservative)
    result.robot = robot.name
    result.inputs = robot.inputs({"q": q_start, "qd": qd_start}, wrench)
    result.inputs["simulation"] = _settings(controller, integrator, dt_value, steps, saturate,
                                            path, aim, gains, robot.model.prismatic)
    if base is not None:
        _body_inputs(robot, result, base, contacts, body.friction_coefficient)
        describe_run(robot.model, run, result, body.friction_coefficient)
    result.notes = notes + result.notes
    result.warnings = moving + result.warnings
    result.run = run
    if output is not None:
        write_run(output, run.columns(), protected)
        result.info["run"] = output
        if output != "-":
            result.notes.append(f"run written to {output}")
    return result


def _choose(value: str, allowed: tuple[str, ...], what: str) -> None:
    if value not in allowed:
        raise InputError(f"{what}: unknown choice '{value}'", f"use one of {', '.join(allowed)}")


def _reference(robot: RobotLike, reference: str | Mapping[str, npt.ArrayLike], notes: list[str]
               ) -> Reference:
    """A Reference from a trajectory file or a {"t", "q"[, "qd", "qdd"]} map of arrays."""
    if isinstance(reference, str):
        layout = read_layout(reference, robot.model)
        chunks = list(read_chunks(layout, robot.model))
        if layout.derived:
            notes.append(f"reference {reference}: derived from q(t) by finite differences: "
                         f"{', '.join(layout.derived)}")
        t, q, qd, qdd = (np.concatenate([getattr(c, key) for c in chunks])
                         for key in ("t", "q", "qd", "qdd"))
        return Reference(t, q, qd, qdd, source=reference)
    unknown = set(reference) - {"t", "q", "qd", "qdd"}
    if unknown or not {"t", "q"} <= set(reference):
        raise InputError("reference: expected a map of arrays t, q [, qd, qdd], got keys "
                         f"{', '.join(sorted(map(str, reference)))}")
    names = robot.model.names
    arrays = {key: _reference_array(reference[key], key, len(names))
              for key in ("t", "q", "qd", "qdd") if key in reference}
    q = arrays["q"]
    if q.ndim != 2 or q.shape[1] != len(names):
        raise InputError(f"reference: q must have one column per joint ({', '.join(names)}), "
                         f"got shape {q.shape}")
    zero = np.zeros_like(q)
    return Reference(arrays["t"], q, arrays.get("qd", zero), arrays.get("qdd", zero))


def _reference_array(values: npt.ArrayLike, key: str, joints: int) -> np.ndarray:
    """One array of a reference map as floats: a flat q, q̇ or q̈ of a one-joint robot is
    its column (one value per sample), any other flat one a single sample."""
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"reference: {key} holds values that are not numbers") from None
    if key == "t" or array.ndim != 1:
        return array
    return array.reshape(-1, 1) if joints == 1 else np.atleast_2d(array)


def _start(robot: RobotLike, q0: Value | None, qd0: Value | None, reference: Reference | None
           ) -> tuple[np.ndarray, np.ndarray]:
    """The initial state: as given, else the reference's first row."""
    if q0 is None and reference is None and not robot.joints:
        return np.zeros(0), np.zeros(0)  # a free body (floating, no joint): nothing to give
    if q0 is None:
        if reference is None:
            raise OptionError("--q0 is required", "give the start pose, or --reference FILE")
        q_start, qd_start, _ = reference.at(reference.start)
        return q_start.copy(), (qd_start.copy() if qd0 is None
                                else robot.values(qd0, "qd", "--qd0"))
    return robot.values(q0, "q", "--q0"), robot.values(qd0, "qd", "--qd0")


def _steps(robot: RobotLike, duration: Value | None, dt: Value, reference: Reference | None,
           notes: list[str]) -> tuple[float, int]:
    """The step [s] and the number of steps, checked."""
    step = as_scalar(dt, units.TIME, "--dt")  # type: ignore[arg-type]
    if not DT_RANGE[0] <= step <= DT_RANGE[1]:
        raise InputError(f"--dt: {step:g} s is outside {DT_RANGE[0]:g} … {DT_RANGE[1]:g} s")
    if duration is None:
        if reference is None:
            raise OptionError("--duration is required", "give e.g. --duration 2s")
        span = reference.end - reference.start
    else:
        span = as_scalar(duration, units.TIME, "--duration")  # type: ignore[arg-type]
    if not 0 < span <= MAX_DURATION:
        raise InputError(f"--duration: {span:g} s is outside (0, {MAX_DURATION:g}] s")
    steps = max(1, round(span / step))
    if steps > MAX_STEPS:
        raise InputError(f"--duration {span:g} s at --dt {step:g} s is {steps} steps; at most "
                         f"{MAX_STEPS} are simulated", "use a larger --dt or a shorter run")
    if abs(steps * step - span) > 1e-9 * span:
        notes.append(f"{steps} steps of {step:g} s: the run lasts {steps * step:.9g} s")
    if reference is not None and reference.start + steps * step > reference.end + 1e-12:
        notes.append(f"the reference ends at t = {reference.end:g} s; after it the "
                     "controller holds its last position at rest")
    return step, steps


def _aim(robot: RobotLike, controller: str, target: Value | None, reference: Reference | None
         ) -> Target | Reference | None:
    """The target or reference of a controller that needs one (exactly one of them)."""
    if controller in ("none", "gravity"):
        for given, option in ((target, "--target"), (reference, "--reference")):
            if given is not None:
                raise OptionError(f"{option} does not go with --controller {controller}",
                                 "use pd-gravity or computed-torque")
        return None
    if (target is None) == (reference is None):
        raise OptionError(f"--controller {controller} needs --target or --reference (one)")
    return reference if reference is not None else Target(robot.values(target, "q", "--target"))


def _gains(robot: RobotLike, controller: str, kp: Value | None, kd: Value | None,
           aim: Target | Reference | None, start: float, notes: list[str]) -> Gains | None:
    """Kp and Kd per joint; Kd defaults to critical damping of the linearised loop."""
    if controller not in GAIN_KINDS:
        for given, option in ((kp, "--kp"), (kd, "--kd")):
            if given is not None:
                raise OptionError(f"{option} does not go with --controller {controller}",
                                 "gains are for pd-gravity and computed-torque")
        return None
    assert aim is not None
    if kp is None:
        raise OptionError(f"--controller {controller} needs --kp",
                         "give one gain for all joints or one per joint")
    kinds = GAIN_KINDS[controller]
    kp_values = gain_vector(robot, kp, kinds["kp"], "--kp")
    if kd is None:
        kd_values = critical_damping(robot.model, controller, aim.at(start)[0], kp_values)
        notes.append("--kd: critical damping of the linearised loop (ζ = 1 without friction)")
    else:
        kd_values = gain_vector(robot, kd, kinds["kd"], "--kd")
    return Gains(kp_values, kd_values)


def gain_vector(robot: RobotLike, value: Value, kinds: tuple[units.Kind, units.Kind],
                what: str) -> np.ndarray:
    """Gains ≥ 0 per joint, SI: one value for all, one per joint, or name=value for all.

    Args:
        kinds: the kind of the gain of a (revolute or continuous, prismatic) joint.
    """
    names = robot.joints
    per_joint = [kinds[int(p)] for p in robot.model.prismatic]
    if isinstance(value, str):
        items = _gain_items(value, names, what)
        values = np.array([item.to_si(kind, f"{what} of joint '{name}'")
                           for item, kind, name in zip(items, per_joint, names, strict=True)])
    else:
        values = _numeric_gains(value, names, per_joint, what)
    if (values < 0).any():
        raise InputError(f"{what}: gains must be ≥ 0, got {', '.join(f'{v:g}' for v in values)}")
    return values


def _gain_items(text: str, names: list[str], what: str) -> list[Item]:
    """One item per joint from text: one value for all, one per joint, or name=value."""
    items = parse_items(text, what)
    named = [item.name is not None for item in items]
    if any(named) and not all(named):
        raise InputError(f"{what}: mix of positional and name=value entries in '{text}'")
    if not all(named):
        if len(items) == 1:
            return items * len(names)
        if len(items) != len(names):
            raise InputError(f"{what}: expected 1 value (for every joint) or {len(names)} (one "
                             f"per joint), got {len(items)}")
        return items
    by_name: dict[str, Item] = {}
    for item in items:
        assert item.name is not None
        if item.name not in names:
            raise NameNotFound(what, "joint", item.name, names)
        if item.name in by_name:
            raise InputError(f"{what}: joint '{item.name}' is given twice")
        by_name[item.name] = item
    missing = [name for name in names if name not in by_name]
    if missing:
        raise InputError(f"{what}: no gain for joint{'s' * (len(missing) > 1)} "
                         f"{', '.join(missing)}", "name every joint, or give one value for all")
    return [by_name[name] for name in names]


def _numeric_gains(value: Value, names: list[str], kinds: list[units.Kind],
                   what: str) -> np.ndarray:
    """Gains given as numbers (SI): a scalar, a sequence, or {joint: value} for all (a
    value of the map may be text with a unit of its joint's kind, as in `kinds`)."""
    if isinstance(value, Mapping):
        missing = [name for name in names if name not in value]
        for name in value:
            if name not in names:
                raise NameNotFound(what, "joint", str(name), names)
        if missing:
            raise InputError(f"{what}: no gain for {', '.join(missing)}")
        return np.array([as_scalar(value[name], kind, f"{what} of joint '{name}'")
                         for name, kind in zip(names, kinds, strict=True)])
    values = np.atleast_1d(np.asarray(value, dtype=float)).reshape(-1)
    if values.size == 1:
        values = np.full(len(names), values[0])
    if values.size != len(names) or not np.isfinite(values).all():
        raise InputError(f"{what}: expected 1 finite value or {len(names)}, got {values.size}")
    return values


def _controller(robot: RobotLike, name: str, q_start: np.ndarray, aim: Target | Reference | None,
                gains: Gains | None, wrench: Wrench | None) -> Controller:
    model = robot.model
    if name == "none":
        return NoTorque(len(robot.joints))
    if name == "gravity":
        return GravityCompensation(model, q_start, wrench)
    assert aim is not None and gains is not None
    if name == "pd-gravity":
        return PDGravity(model, aim, gains, wrench)
    return ComputedTorque(model, aim, gains, wrench, robot.loads.friction)


def _whole_body(plant: FloatingPlant, robot: RobotLike, name: str, q_start: np.ndarray,
                aim: Target | Reference | None, gains: Gains | None,
                wrench: Wrench | None) -> Controller:
    """The controller of a floating robot (`dynamics.simulation.whole_body`)."""
    if name == "none":
        return NoTorque(len(robot.joints))
    if name == "gravity":
        return whole_body.WholeBodyGravity(plant, q_start, wrench)
    assert aim is not None and gains is not None
    if name == "pd-gravity":
        return whole_body.WholeBodyPD(plant, aim, gains, wrench)
    return whole_body.WholeBodyComputedTorque(plant, aim, gains, wrench, robot.loads.friction)


def _require_holdable(robot: RobotLike, q_start: np.ndarray, qd_start: np.ndarray,
                      base: BaseState, contacts: list[Contact]) -> None:
    """Refuse a start state whose contacts no motion holds: redundant contacts that its
    velocities move relative to each other (whether J q̈ + J̇ q̇ = 0 has a solution does
    not depend on the torques, so one constrained solve at τ = 0 tells).

    Raises:
        ModelError: they conflict (the message of `constrained_forward`).
    """

    model = robot.model
    constrained_forward(model, configuration(model, q_start, base),
                        full_velocity(model, base, qd_start), np.zeros(model.model.nv),
                        contacts)


def _moving_at_start(robot: RobotLike, q_start: np.ndarray, qd_start: np.ndarray,
                     base: BaseState, contacts: list[Contact]) -> list[str]:
    """A warning for each contact the start velocities move (J q̇0 ≠ 0): the run keeps
    its velocity (J q̈ = −J̇ q̇) rather than holding it where it was at t = 0."""

    model = robot.model
    v = full_velocity(model, base, qd_start)
    motion = contact_motion(model, configuration(model, q_start, base), v,
                            np.zeros(model.model.nv), contacts)
    tolerance = 1e-9 * max(1.0, float(np.abs(v).max()))
    return [f"contact '{m.contact.frame}' moves at {np.linalg.norm(m.velocity[:3]):.3g} m/s "
            "at the start (J q̇0 ≠ 0, world axes): the run keeps it moving as it was "
            "instead of holding it where it is at t = 0 (its drift is in the summary); "
            "give a --base-twist and --qd0 that leave it still"
            for m in motion if np.abs(m.velocity).max() > tolerance]


def _body_inputs(robot: RobotLike, result: Result, base: BaseState, contacts: list[Contact],
                 friction_coefficient: float) -> None:
    """The floating base's start and the contacts into the result's inputs."""
    result.inputs["base"] = {"type": "floating", "frame": robot.model.base_frame,
                             "pose": [float(v) for v in base.pose],
                             "twist": [float(v) for v in base.twist],
                             "acceleration": [0.0] * 6}
    if contacts:
        result.inputs["contacts"] = [c.text for c in contacts]
        result.inputs["simulation"]["friction_coefficient"] = friction_coefficient


def _dissipates(robot: RobotLike) -> bool:
    """Whether friction acts: on, and some joint has damping or Coulomb friction."""
    return robot.loads.friction and any(
        joint.damping or joint.friction for joint in robot.model.every_joint)


def _settings(controller: str, integrator: str, dt: float, steps: int, saturate: bool,
              reference: str | None, aim: Target | Reference | None, gains: Gains | None,
              prismatic: list[bool]) -> dict[str, object]:
    """The simulation's settings for the result's inputs (JSON-ready, SI)."""
    record: dict[str, object] = {"controller": controller, "integrator": integrator, "dt": dt,
                              "steps": steps, "saturate": saturate}
    if reference is not None:
        record["reference"] = reference
    if isinstance(aim, Target):
        record["target"] = [float(v) for v in aim.q]
    if gains is not None:
        kinds = GAIN_KINDS[controller]
        record["kp"] = [float(v) for v in gains.kp]
        record["kd"] = [float(v) for v in gains.kd]
        record["gain_units"] = {key: [kinds[key][int(p)].si for p in prismatic]
                                for key in ("kp", "kd")}
    return record
