"""Where a calculation's state comes from: given values, an SRDF stance, a joint state.

`posture` puts --q (and --base-pose) over an SRDF `<group_state>`; `joint_state` takes
q (and q̇ and the effort) from a joint-state file and merges it with --qd, --qdd, --tau,
which win. `Robot.gravity`, `inverse`, `forward`, `wrench` and `simulate` take `srdf=`,
`stance=` and `state=` through them, so Python users get what the command line does; the
CLI calls them itself (before the calculation) to say its usage errors as click does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from robodyn.errors import InputError, OptionError
from robodyn.values.coerce import Value

#: What a joint state's values can serve as, per command.
USES = ("qd", "qdd", "tau", "measured")

if TYPE_CHECKING:  # a protocol only the type checker reads: creating it costs start-up time

    class Posed(Protocol):
        """What `posture` and `joint_state` need of a robot (a `Robot`)."""

        model: Any

        @property
        def joints(self) -> list[str]:
            """The joints every vector has one value for, in order."""
            ...

        def values(self, value: Value | None, quantity: str, what: str | None = None) -> Any:
            """One SI value per joint for a quantity."""
            ...

        def read_state(self, source: Any = "-") -> Any:
            """The first joint state of a file or stream."""
            ...


@dataclass(frozen=True, eq=False)  # its values may be arrays: compared by identity
class Posture:
    """The state a calculation runs at, with what the user should be told.

    Attributes:
        q: joint positions [rad|m] (text, numbers or {joint: value}); None if none given.
        qd, qdd, tau: velocities [rad/s|m/s], accelerations [rad/s²|m/s²], torques
            [N·m|N], or None.
        measured: a joint state's effort [N·m|N] to compare with, or None.
        base_pose: a floating base's pose (text, or x y z qx qy qz qw [m]), or None.
        notes: where the state came from, what it lacked (for the result's notes).
        warnings: stance joints that are not the robot's (for the result's warnings).
    """

    q: Value | None = None
    qd: Value | None = None
    qdd: Value | None = None
    tau: Value | None = None
    measured: Value | None = None
    base_pose: Value | None = None
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()


def posture(robot: Posed, q: Value | None, base_pose: Value | None = None, *,
            srdf: str | None = None, stance: str | None = None,
            flag: str = "--q") -> Posture:
    """q (and the base pose) of an SRDF stance, overridden by `q` and `base_pose`.

    Named values of `q` ("elbow=0.3") replace the stance's joints one by one; positional
    values replace the whole stance. The stance's base pose applies to a floating robot
    only. Without `srdf`, `q` is required, unless the robot has no joint (a free body).

    Raises:
        OptionError: a stance without an SRDF, or no `q` and no SRDF (`flag` named).
        InputError: an unreadable SRDF, no such stance, a bad value of `q`.
    """
    if stance and not srdf:
        raise OptionError("--stance needs --srdf FILE")
    if not srdf:
        if q is None and robot.joints:
            raise OptionError(f"{flag} is required")
        return Posture(q=q, base_pose=base_pose)
    from robodyn.description.stance import read_stance

    chosen = read_stance(srdf, stance)
    known = {joint: value for joint, value in chosen.joints.items() if joint in robot.joints}
    ignored = sorted(set(chosen.joints) - set(robot.joints))
    if chosen.joints and not known:
        raise InputError(f"{srdf}: stance '{chosen.name}' names none of the robot's joints "
                         f"({', '.join(ignored[:6])}{' …' if len(ignored) > 6 else ''})",
                         "is the SRDF for this robot?")
    many = len(ignored) != 1
    warnings = () if not ignored else (
        f"stance '{chosen.name}': {len(ignored)} joint{'s' * many} {'are' if many else 'is'} "
        f"not the robot's own and {'are' if many else 'is'} ignored "
        f"({', '.join(ignored[:6])}{' …' if len(ignored) > 6 else ''})",)
    values: Value = known if q is None else _over_stance(robot, q, known, flag)
    if base_pose is None and chosen.base is not None and robot.model.floating:
        base_pose = chosen.base
    first = " (its first)" if stance is None else ""
    note = (f"joint positions from stance '{chosen.name}' of {srdf}{first}"
            + ("" if q is None else f", {flag} over it"))
    return Posture(q=values, base_pose=base_pose, notes=(note,), warnings=warnings)


def _over_stance(robot: Posed, q: Value, stance: dict[str, float], flag: str) -> Value:
    """`q` over a stance's {joint: value}: named values one by one, positional ones all."""
    from robodyn.values.vectors import parse_items

    if isinstance(q, Mapping):
        named = True
    elif isinstance(q, str):
        named = all(item.name for item in parse_items(q, flag))
    else:
        named = False
    if not named:
        return robot.values(q, "q", flag)  # positional: the stance is replaced
    given = robot.values(q, "q", flag)
    names = list(q) if isinstance(q, Mapping) else [
        str(item.name) for item in parse_items(str(q), flag)]
    merged = dict(stance)
    for name in names:
        merged[name] = float(given[robot.joints.index(name)])
    return merged


def joint_state(robot: Posed, state: Any, uses: tuple[str, ...] = (), *,
                q: Value | None = None, qd: Value | None = None, qdd: Value | None = None,
                tau: Value | None = None, base_pose: Value | None = None,
                srdf: str | None = None, stance: str | None = None,
                flag: str = "--q") -> Posture:
    """The state of a calculation: from a joint state (a file, "-" for stdin, a text
    stream or a `runs.stream.StateValues`), merged with the values given, or (state
    None) from `q` over an SRDF stance.

    The joint state gives q (its positions), and where `uses` names them q̇ ("qd", its
    velocities), the measured τ ("measured") or the applied τ ("tau"), from its efforts;
    a `qd` or `tau` given wins over the state's. "qdd" in `uses` notes that a state has
    no acceleration.

    Raises:
        OptionError: `q`, `srdf` or `stance` with a state (both give q); "tau" used and
            neither given nor in the state.
        InputError: an unreadable state, a joint it lacks.
    """
    if state is None:  # the stance gives q (and the base pose); the rest is as given
        return dataclasses.replace(posture(robot, q, base_pose, srdf=srdf, stance=stance,
                                           flag=flag), qd=qd, qdd=qdd, tau=tau)
    for name, value in (("q", q), ("srdf", srdf), ("stance", stance)):
        if value is not None:
            raise OptionError(f"--{name} and --state both give q: use one")
    read = robot.read_state(state) if isinstance(state, str) or hasattr(
        state, "read") else state
    if not all(hasattr(read, key) for key in ("q", "qd", "tau", "stamp", "source")):
        raise InputError(f"--state: expected a joint state file, \"-\" (stdin), a text "
                         f"stream or what read_state returns, got {type(state).__name__}",
                         "give positions as q= (text, numbers or a {joint: value} map)")
    notes: list[str] = []
    if "qd" in uses and qd is None:
        qd = read.qd
        if qd is None:
            notes.append("the joint state has no velocity: q̇ = 0")
    if "tau" in uses and tau is None:
        if read.tau is None:
            raise OptionError("the joint state has no effort: give --tau")
        tau = read.tau
    if "qdd" in uses and qdd is None:
        notes.append("a joint state has no acceleration: q̈ = 0 (give --qdd)")
    measured = None
    if "measured" in uses and read.tau is not None:
        measured = _measured_efforts(robot, read.tau, notes)
    stamp = "" if read.stamp is None else f" (stamp {seconds(read.stamp)} s)"
    return Posture(q=read.q, qd=qd, qdd=qdd, tau=tau, base_pose=base_pose,
                   measured=measured, notes=(f"state from {read.source}{stamp}", *notes))


def _measured_efforts(robot: Posed, efforts: Value, notes: list[str]) -> Value:
    """A joint state's efforts ({joint: value}) as the measurement: a joint whose effort
    is NaN (one with no torque sensor, as a gripper's) was not measured, as in a run."""
    if not isinstance(efforts, Mapping):
        return efforts
    missing = [str(name) for name, v in efforts.items()
               if isinstance(v, float) and np.isnan(v)]
    if not missing:
        return efforts
    notes.append("the joint state has no effort (NaN) for " + ", ".join(missing)
                 + ": not measured")
    return {name: v for name, v in efforts.items() if str(name) not in missing}


def seconds(stamp: int) -> str:
    """A stamp [ns] as seconds with every digit: 1700000000.000000005."""
    return f"{stamp // 1_000_000_000}.{stamp % 1_000_000_000:09d}"
