"""Reading the vectors and matrices a user types: "0, 30 deg, 100 mm", "elbow = 30deg".

A vector is values separated by commas and/or spaces, optionally in brackets, each a
number (or a simple expression of numbers and pi: "-pi/2", "3*pi/4") with an optional
unit, or `name=value` pairs for named joints (the others are 0). A number without a unit
is in the SI unit of its kind, except that a unit written once after a list of bare
numbers ("1 1 1 0 0 0 deg", "0 0 50 mm") applies to all of them. Every value returned
is a finite SI float of magnitude at most 1e12.
"""

import math
import re
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from robodyn.errors import InputError, NameNotFound, visible
from robodyn.values import units
from robodyn.values.units import Kind

MAX_MAGNITUDE = 1e12  # as for URDF numbers: no robot quantity is larger, in SI
_NUMBER = r"(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
_ATOM = rf"(?:{_NUMBER}|pi|π)"
# The patterns are compiled on first use (re caches them): plain numbers never need them.
_EXPRESSION = rf"[+-]?{_ATOM}(?:\s*[*/]\s*{_ATOM}|(?<=[0-9])(?:pi|π))*"
_RECIPROCAL = r"1/(?!pi\b|π)[A-Za-z]"  # "1/s", "1/s^2": a unit, not 1 ÷ s
_NAMED = r"([A-Za-z_][\w.\-/:]*)=(.*)"
# The characters of plain decimal numbers: with only these, float() reads exactly the
# numbers _NUMBER matches (with a sign), as no underscore, space, inf or nan can occur.
_DECIMAL_CHARACTERS = frozenset("0123456789.eE+-")

#: The kind of each joint quantity, for (revolute or continuous, prismatic) joints.
JOINT_QUANTITY_KINDS: dict[str, tuple[Kind, Kind]] = {
    "q": (units.ANGLE, units.LENGTH),
    "qd": (units.ANGULAR_VELOCITY, units.VELOCITY),
    "qdd": (units.ANGULAR_ACCELERATION, units.ACCELERATION),
    "tau": (units.TORQUE, units.FORCE),
}


class Item(NamedTuple):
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
        value = units.to_si(self.number, self.unit, kind, what) if self.unit else self.number
        if not math.isfinite(value) or abs(value) > MAX_MAGNITUDE:
            raise InputError(f"{what}: '{self.text}' exceeds {MAX_MAGNITUDE:g} in SI units",
                             "no robot quantity is that large; check the unit")
        return value


def _evaluate(expression: str) -> float:
    """The value of a checked expression of numbers and pi joined by * and /."""
    text = expression.replace("π", "pi")
    sign = -1.0 if text.startswith("-") else 1.0
    text = re.sub(r"(?<=[0-9])pi", "*pi", text.lstrip("+-"))
    value, operator = 1.0, "*"
    for token in re.split(r"\s*([*/])\s*", text):
        if token in ("*", "/"):
            operator = token
            continue
        number = math.pi if token == "pi" else float(token)
        value = value * number if operator == "*" else value / number if number else math.inf
    return sign * value


def _split_value(text: str, option: str) -> tuple[float, str]:
    """Split "30 deg" into (30.0, "deg"), "-pi/2" into (-1.5708, "")."""
    stripped = text.strip()
    match = re.match(_EXPRESSION, stripped)
    if match is None:
        raise InputError(
            f"{option}: '{stripped}' is not a number",
            "write numbers, each with an optional unit, e.g. \"0, 30 deg, 0.1 m\"")
    number = _evaluate(match.group())
    if not math.isfinite(number):
        raise InputError(f"{option}: '{stripped}' is not a finite number")
    return number, stripped[match.end():].strip()


def _starts_value(token: str) -> bool:
    """Whether a token begins a new value (a number or a name=value pair); a reciprocal
    unit ("1/s²") does not. No unit begins with a sign, a point or a digit, and words
    float() reads ("nan", "inf") are meant as numbers: each is a value, so its message
    is "'nan' is not a number", not a count of values that hid it in a unit."""
    if re.match(_RECIPROCAL, token):
        return False
    if (token and token[0] in "+-.0123456789") or re.match(_NAMED, token, re.DOTALL):
        return True
    try:
        float(token)
    except ValueError:
        return bool(re.match(_EXPRESSION, token))
    return True


def _tokens(text: str, option: str) -> list[str]:
    """Values as written: separators are commas and spaces; a unit joins its number.

    Raises:
        InputError: an empty field between commas ("1,,1"), before the first or after the
            last: dropping it would shift every later value to the next joint.
    """
    shown = text
    text = text.strip()
    if text[:1] in "[(" and text[-1:] in "])":
        text = text[1:-1]
    text = re.sub(r"\s*=\s*", "=", text)
    text = re.sub(r"\s*([*/])\s*", r"\1", text)  # "pi / 2", "N * m" are one token
    pieces: list[str] = []
    chunks = text.split(",")
    for chunk in chunks:
        if not chunk.strip() and len(chunks) > 1:  # no hidden character: parse_items
            raise InputError(f"{option}: empty value at position {len(pieces) + 1} of "
                             f"'{visible(shown)}'",
                             "separate the values by one comma, or by spaces")
        start = len(pieces)
        for token in chunk.split():
            if len(pieces) > start and not _starts_value(token):
                pieces[-1] += " " + token  # a unit written apart from its number
            else:
                pieces.append(token)
    return pieces


def parse_items(text: str, option: str) -> list[Item]:
    """Split a vector's text into items.

    Raises:
        InputError: an empty vector or field, a value that is not a number, a control or
            format character.
    """
    _refuse_hidden(text, option)
    plain = _plain_numbers(text)
    return plain if plain is not None else _items(text, option)


def _refuse_hidden(text: str, option: str) -> None:
    """Refuse a hidden character (`hidden.refuse_hidden`): a control or format
    character, a line or paragraph separator or a lone surrogate."""
    if text.isprintable():  # the usual value: nothing hidden
        return
    # Dispatch point: unicodedata's tables (robodyn.values.hidden) cost start-up time
    # and only a value with a character that is not printable needs them.
    from robodyn.values.hidden import refuse_hidden

    refuse_hidden(text, option)


def _items(text: str, option: str) -> list[Item]:
    """`parse_items` by the general grammar."""
    pieces = _tokens(text, option)
    if not pieces:
        raise InputError(f"{option}: no values given",
                         "write numbers separated by spaces or commas")
    items = []
    for piece in pieces:
        named = re.match(_NAMED, piece, re.DOTALL)
        name, value = (named.group(1), named.group(2)) if named else (None, piece)
        number, unit = _split_value(value, option)
        items.append(Item(name, number, unit, piece))
    return items


def _plain_numbers(text: str) -> list[Item] | None:
    """The items of a vector of plain finite decimal numbers ("0 -0.785, 1e-3"), read
    without the general grammar; None for anything else (units, names, pi, brackets, an
    empty field between commas)."""
    if "," in text and any(not chunk.strip() for chunk in text.split(",")):
        return None
    items = []
    for token in text.replace(",", " ").split():
        if not _DECIMAL_CHARACTERS.issuperset(token):
            return None
        try:
            number = float(token)
        except ValueError:
            return None
        if not math.isfinite(number):
            return None
        items.append(Item(None, number, "", token))
    return items or None


def _understood(items: list[Item]) -> str:
    shown = ", ".join(item.text for item in items[:12])
    return shown + (" …" if len(items) > 12 else "")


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
        raise InputError(f"{option}: expected {size} values, got {len(items)}: "
                         f"{_understood(items)}")
    shared = items[-1].unit if all(not item.unit for item in items[:-1]) else ""
    values = []
    for index, item in enumerate(items):
        if shared and not item.unit:
            item = Item(None, item.number, shared, item.text)
        # one value (a scalar, a map's or a list's entry) is the option itself
        values.append(item.to_si(kind, option if size == 1 else f"{option} entry {index + 1}"))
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
    missing: float = 0.0,
) -> np.ndarray:
    """Read one value per joint: positional, or `name=value` pairs (others `missing`).

    Args:
        text: what the user typed.
        names: the joints, in the order of the vector.
        prismatic: per joint, whether it is prismatic (else revolute or continuous).
        quantity: "q", "qd", "qdd" or "tau": sets the kind of each value.
        option: the option it came from, for messages.
        missing: the value of a joint name=value pairs leave out: 0 for a state (a
            joint at rest), NaN for a measurement (not measured).

    Returns:
        One SI value per joint (rad or m, rad/s or m/s, …, N·m or N).

    Raises:
        InputError: a wrong count, an unknown or repeated joint name, a wrong unit.
    """
    if not names and not text.strip():
        return np.zeros(0)  # a robot without joints (a free body): nothing to give
    items = parse_items(text, option)
    kinds = [JOINT_QUANTITY_KINDS[quantity][int(p)] for p in prismatic]
    values = np.full(len(names), missing)
    named = [item.name is not None for item in items]
    if all(named):
        index_of = {name: i for i, name in enumerate(names)}
        seen: set[str] = set()
        for item in items:
            assert item.name is not None
            if item.name not in index_of:
                raise NameNotFound(option, "joint", item.name, names)
            if item.name in seen:
                raise InputError(f"{option}: joint '{item.name}' is given twice")
            seen.add(item.name)
            i = index_of[item.name]
            values[i] = item.to_si(kinds[i], f"{option} of joint '{item.name}'")
        return values
    if any(named):
        raise InputError(
            f"{option}: mix of positional and name=value entries in '{text}'",
            "give one value per joint, or only name=value pairs")
    if not names:  # a free body: no value is expected, and no joint to name in a hint
        raise InputError(f"{option}: expected no values (the robot has no joint), got "
                         f"{len(items)}: {_understood(items)}", "give none")
    if len(items) != len(names):
        shown = ", ".join(names[:12]) + (" …" if len(names) > 12 else "")
        raise InputError(
            f"{option}: expected {len(names)} value{'s' * (len(names) != 1)}, one per joint "
            f"({shown}), got {len(items)}: {_understood(items)}",
            f"or name only some joints: \"{names[-1]}=0.5\"")
    values[-1] = items[-1].to_si(kinds[-1], f"{option} of joint '{names[-1]}'")
    items = _shared_unit(items, kinds, names, prismatic, option)
    for i, item in enumerate(items[:-1]):
        values[i] = item.to_si(kinds[i], f"{option} of joint '{names[i]}'")
    return values


def _shared_unit(items: list[Item], kinds: Sequence[Kind], names: Sequence[str],
                 prismatic: Sequence[bool], option: str) -> list[Item]:
    """The items with a unit written once after bare numbers ("1 1 1 0 0 0 deg") given to
    each of them, as people read it; mixed units ("0, 30 deg, 100 mm") stay per value. A
    bare 0 is 0 in any unit, so "0, 0, 9.81 m/s^2" fits revolute joints before a prismatic.

    Raises:
        InputError: the shared unit does not fit a joint's kind (deg for a prismatic one).
    """
    unit = items[-1].unit
    if len(items) < 2 or not unit or any(item.unit for item in items[:-1]):
        return items
    for i in range(len(items) - 1):
        if kinds[i] != kinds[-1] and items[i].number != 0:  # a bare 0 is 0 in any unit
            kind = kinds[i]
            raise InputError(
                f"{option}: the unit '{unit}' after the last value applies to every value, "
                f"but joint '{names[i]}' is {'prismatic' if prismatic[i] else 'revolute'} "
                f"and takes {kind.article} {kind.name}",
                "give each value its own unit, e.g. \"0 rad, 30 deg, 100 mm\", or name the "
                "joints: \"joint=30 deg\"")
    return [Item(item.name, item.number, unit if kind == kinds[-1] else "", item.text)
            for item, kind in zip(items[:-1], kinds, strict=False)] + items[-1:]


def parse_matrix(text: str, option: str) -> np.ndarray:
    """Read a matrix written row by row, rows separated by ';' ("4 1; 1 2")."""
    text = text.strip()
    if text[:1] == "[" and text[-1:] == "]":
        text = text[1:-1]
    rows = [row for row in re.split(r";|\]\s*,?\s*\[", text) if row.strip(" []")]
    if not rows:
        raise InputError(f"{option}: no values given", "write rows separated by ';': \"4 1; 1 2\"")
    parsed = [parse_vector(row.strip(" []"), units.NUMBER, option) for row in rows]
    if len({len(row) for row in parsed}) != 1:
        raise InputError(f"{option}: rows of different lengths in '{text}'")
    return np.array(parsed)
