"""Reading the vectors and matrices a user types: "0, 30 deg, 100 mm", "elbow=30deg".

A vector is numbers separated by commas or spaces, each with an optional unit, or
`name=value` pairs for named joints (the others are 0). A number without a unit is in
the SI unit of its kind. Every value returned is an SI float.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robodyn import units
from robodyn.errors import InputError
from robodyn.units import Kind

_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_NAMED = re.compile(r"\s*([A-Za-z_][\w.\-/]*)\s*=\s*(.*)", re.DOTALL)

#: The kind of each joint quantity, for (revolute or continuous, prismatic) joints.
JOINT_QUANTITY_KINDS: dict[str, tuple[Kind, Kind]] = {
    "q": (units.ANGLE, units.LENGTH),
    "qd": (units.ANGULAR_VELOCITY, units.VELOCITY),
    "qdd": (units.ANGULAR_ACCELERATION, units.ACCELERATION),
    "tau": (units.TORQUE, units.FORCE),
}


@dataclass(frozen=True)
class Item:
    """One value as the user wrote it.

    Attributes:
        name: the joint name of a `name=value` item, else None.
        number: the magnitude.
        unit: the unit written after it, or "" for none.
        text: the item as written, for messages.
    """

    name: str | None
    number: float
    unit: str
    text: str

    def to_si(self, kind: Kind, what: str) -> float:
        """This value in the SI unit of `kind` (a bare number already is)."""
        if not self.unit:
            return self.number
        return units.to_si(self.number, self.unit, kind, what)


def _split_value(text: str, option: str) -> tuple[float, str]:
    """Split "30 deg" into (30.0, "deg"); raise if it does not start with a finite number."""
    stripped = text.strip()
    match = _NUMBER.match(stripped)
    if match is None:
        raise InputError(
            f"{option}: '{stripped}' is not a number",
            "write finite numbers, each with an optional unit, e.g. \"0, 30 deg, 0.1 m\"",
        )
    number = float(match.group())
    if not math.isfinite(number):
        raise InputError(f"{option}: '{stripped}' is not a finite number")
    return number, stripped[match.end() :].strip()


def _starts_value(token: str) -> bool:
    """Whether a token begins a new value (a number or a name=value pair)."""
    return bool(_NUMBER.match(token)) or bool(_NAMED.match(token))


def parse_items(text: str, option: str) -> list[Item]:
    """Split a vector's text into items.

    Args:
        text: what the user typed.
        option: the option it came from, for messages ("--q").

    Returns:
        The items in order.

    Raises:
        InputError: an empty vector or a value that is not a number.
    """
    if "," in text:
        pieces = [p for p in (s.strip() for s in text.split(",")) if p]
    else:
        pieces = []
        for token in text.split():
            if pieces and not _starts_value(token):
                pieces[-1] += " " + token  # a unit written apart from its number
            else:
                pieces.append(token)
    if not pieces:
        raise InputError(f"{option}: no values given",
                         "write numbers separated by spaces or commas")
    items = []
    for piece in pieces:
        named = _NAMED.match(piece)
        name, value = (named.group(1), named.group(2)) if named else (None, piece)
        number, unit = _split_value(value, option)
        items.append(Item(name, number, unit, piece))
    return items


def parse_vector(text: str, kind: Kind, option: str, size: int | None = None) -> np.ndarray:
    """Read a vector whose entries all have one kind ("0 0 -9.81", "10 0 0 N").

    A unit written only after the last number applies to all of them ("0 0 50 mm").

    Args:
        text: what the user typed.
        kind: the kind of every entry.
        option: the option it came from, for messages.
        size: the number of entries required, or None for any.

    Returns:
        The entries in the SI unit of `kind`.
    """
    items = parse_items(text, option)
    if any(item.name for item in items):
        raise InputError(f"{option}: expected plain values, got '{text}'")
    if size is not None and len(items) != size:
        raise InputError(f"{option}: expected {size} values, got {len(items)} in '{text}'")
    shared = items[-1].unit if all(not item.unit for item in items[:-1]) else ""
    values = []
    for index, item in enumerate(items):
        if shared and not item.unit:
            item = Item(None, item.number, shared, item.text)
        values.append(item.to_si(kind, f"{option} entry {index + 1}"))
    return np.array(values, dtype=float)


def parse_scalar(text: str, kind: Kind, option: str) -> float:
    """Read one value with an optional unit ("2 kg", "500 g")."""
    return float(parse_vector(text, kind, option, size=1)[0])


def parse_joint_vector(
    text: str,
    names: Sequence[str],
    prismatic: Sequence[bool],
    quantity: str,
    option: str,
) -> np.ndarray:
    """Read one value per joint: positional, or `name=value` pairs (others 0).

    Args:
        text: what the user typed.
        names: the joints, in the model's order.
        prismatic: per joint, whether it is prismatic (else revolute or continuous).
        quantity: "q", "qd", "qdd" or "tau": sets the kind of each value.
        option: the option it came from, for messages.

    Returns:
        One SI value per joint (rad or m, rad/s or m/s, …, N·m or N).

    Raises:
        InputError: a wrong count, an unknown or repeated joint name, a wrong unit.
    """
    items = parse_items(text, option)
    kinds = [JOINT_QUANTITY_KINDS[quantity][int(p)] for p in prismatic]
    values = np.zeros(len(names))
    named = [item.name is not None for item in items]
    if all(named):
        index_of = {name: i for i, name in enumerate(names)}
        seen: set[str] = set()
        for item in items:
            assert item.name is not None
            if item.name not in index_of:
                raise InputError(
                    f"{option}: no joint named '{item.name}'",
                    f"the joints are {', '.join(names)}",
                )
            if item.name in seen:
                raise InputError(f"{option}: joint '{item.name}' is given twice")
            seen.add(item.name)
            i = index_of[item.name]
            values[i] = item.to_si(kinds[i], f"{option} of joint '{item.name}'")
        return values
    if any(named):
        raise InputError(
            f"{option}: mix of positional and name=value entries in '{text}'",
            "give one value per joint, or only name=value pairs",
        )
    if len(items) != len(names):
        raise InputError(
            f"{option}: expected {len(names)} values, one per joint ({', '.join(names)}), "
            f"got {len(items)}",
            "or name only some joints: \"elbow=30 deg\"",
        )
    for i, item in enumerate(items):
        values[i] = item.to_si(kinds[i], f"{option} of joint '{names[i]}'")
    return values


def parse_matrix(text: str, option: str) -> np.ndarray:
    """Read a matrix written row by row, rows separated by ';' ("4 1; 1 2")."""
    rows = [row for row in text.split(";") if row.strip()]
    if not rows:
        raise InputError(f"{option}: no values given", "write rows separated by ';': \"4 1; 1 2\"")
    parsed = [parse_vector(row, units.NUMBER, option) for row in rows]
    if len({len(row) for row in parsed}) != 1:
        raise InputError(f"{option}: rows of different lengths in '{text}'")
    return np.array(parsed)
