"""Named stances from an SRDF: `<group_state name="standing">` joint values and base pose.

An SRDF (the semantic description beside a URDF) names configurations such as
"standing" or "half_sitting". A `root_joint` entry (Pinocchio's name for the free-flyer),
or one naming the SRDF's own `<virtual_joint type="floating">`, is the floating base's
pose x y z qx qy qz qw (Pinocchio's order); the other entries are joint positions [rad]
or [m]. The file is read like a URDF: safely, bounded.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robodyn.description.structure import parse_numbers
from robodyn.description.xml import decode, parse_xml
from robodyn.errors import InputError, NameNotFound
from robodyn.files import read_input

MAX_BYTES = 8 * 1024 * 1024
ROOT = "root_joint"
UNIT = (0.9, 1.1)  # the lengths a base quaternion may have (it is then normalised)


@dataclass(frozen=True)
class Stance:
    """A named configuration.

    Attributes:
        name: its name in the SRDF.
        joints: joint name → position [rad] or [m].
        base: the floating base's pose (x y z qx qy qz qw), or None.
    """

    name: str
    joints: dict[str, float]
    base: np.ndarray | None


def read_stance(path: str, name: str | None = None) -> Stance:
    """The stance `name` (default: the first one) of an SRDF file.

    Raises:
        InputError: unreadable or malformed file, no such stance (the names are listed),
            a value that is not a number.
    """
    data = read_input(Path(path), "SRDF", MAX_BYTES)
    root = parse_xml(decode(data, path), path)
    states = {state.get("name"): state for state in root.iterfind("group_state")}
    if not states:
        raise InputError(f"{path}: the SRDF names no stance (<group_state>)")
    chosen = name or next(iter(states))
    if chosen not in states:
        raise NameNotFound(f"{path}: --stance", "stance", chosen, list(states))
    roots = {ROOT} | {str(joint.get("name")) for joint in root.iterfind("virtual_joint")
                      if joint.get("type") == "floating"}
    joints: dict[str, float] = {}
    base = None
    for entry in states[chosen].iterfind("joint"):
        values = parse_numbers(entry.get("value") or "")
        if not values:
            raise InputError(f"{path}:{entry.sourceline}: joint '{entry.get('name')}' of "
                             f"stance '{chosen}' has no numeric value")
        if entry.get("name") in roots:
            if len(values) != 7:
                raise InputError(f"{path}:{entry.sourceline}: {entry.get('name')} takes 7 "
                                 "values (x y z qx qy qz qw)")
            norm = float(np.linalg.norm(values[3:]))
            if not UNIT[0] < norm < UNIT[1]:  # as --base-pose's quaternion is judged
                raise InputError(f"{path}:{entry.sourceline}: {entry.get('name')} of stance "
                                 f"'{chosen}': the quaternion "
                                 f"({', '.join(f'{v:g}' for v in values[3:])}) has length "
                                 f"{norm:g}, not 1", "give qx qy qz qw of a rotation")
            base = np.array(values)
        else:
            joints[str(entry.get("name"))] = values[0]
    return Stance(chosen, joints, base)
