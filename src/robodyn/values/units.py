"""Physical units at the edges: what a user writes after a number, converted to SI.

Inside robodyn every float is SI. The units engineers write every day (deg, mm, g, kg,
N·m, rad/s², kg·m², °, rpm …, products, quotients and powers of them, in any of the
spellings "N*m", "N m", "N·m", "Nm") are read by the small parser here, in
microseconds and without importing pint. Anything else goes to pint (loaded on first
use, ~0.3 s, no cache on disk); a test checks every unit of the table against pint
(tests/values/test_units.py). Kept for its measured gain: benchmarks/startup.py (a
one-off `gravity --q "… deg"` would pay pint's import, most of its run).
Angles are a dimension of their own here, so "3 kg" is never an angle and "30 deg" is
never a number.
"""

from __future__ import annotations

import math
import re
from functools import cache
from typing import TYPE_CHECKING, NamedTuple

from robodyn.errors import InputError

if TYPE_CHECKING:
    import pint

# Dimensions: (mass, length, time, angle).
Dimension = tuple[int, int, int, int]


class Kind(NamedTuple):
    """A physical kind of value and its SI unit.

    Attributes:
        name: what it is called in messages ("angle", "torque").
        si: the SI unit, pint-parsable and ASCII ("rad", "N*m", "m/s^2").
        pretty: the same unit for tables ("rad", "N·m", "m/s²").
        examples: units a user may write, for messages.
        dimension: exponents of (kg, m, s, rad).
    """

    name: str
    si: str
    pretty: str
    examples: str
    dimension: Dimension = (0, 0, 0, 0)

    @property
    def article(self) -> str:
        """'a' or 'an', for messages."""
        return "an" if self.name[0] in "aeiou" else "a"


ANGLE = Kind("angle", "rad", "rad", "rad, deg", (0, 0, 0, 1))
LENGTH = Kind("length", "m", "m", "m, mm", (0, 1, 0, 0))
ANGULAR_VELOCITY = Kind("angular velocity", "rad/s", "rad/s", "rad/s, deg/s", (0, 0, -1, 1))
VELOCITY = Kind("velocity", "m/s", "m/s", "m/s, mm/s", (0, 1, -1, 0))
ANGULAR_ACCELERATION = Kind("angular acceleration", "rad/s^2", "rad/s²", "rad/s^2, deg/s^2",
                            (0, 0, -2, 1))
ACCELERATION = Kind("acceleration", "m/s^2", "m/s²", "m/s^2, mm/s^2", (0, 1, -2, 0))
TORQUE = Kind("torque", "N*m", "N·m", "N*m, Nm, mN*m", (1, 2, -2, 0))
FORCE = Kind("force", "N", "N", "N, kN", (1, 1, -2, 0))
MASS = Kind("mass", "kg", "kg", "kg, g", (1, 0, 0, 0))
INERTIA = Kind("moment of inertia", "kg*m^2", "kg·m²", "kg*m^2, kg*cm^2", (1, 2, 0, 0))
POWER = Kind("power", "W", "W", "W, kW", (1, 2, -3, 0))
TIME = Kind("time", "s", "s", "s, ms", (0, 0, 1, 0))
ENERGY = Kind("energy", "J", "J", "J, kJ", (1, 2, -2, 0))
STIFFNESS = Kind("angular stiffness", "N*m/rad", "N·m/rad", "N*m/rad, N*m/deg", (1, 2, -2, -1))
LINEAR_STIFFNESS = Kind("stiffness", "N/m", "N/m", "N/m, N/mm", (1, 0, -2, 0))
DAMPING = Kind("angular damping", "N*m*s/rad", "N·m·s/rad", "N*m*s/rad, N*m*s/deg",
               (1, 2, -1, -1))
LINEAR_DAMPING = Kind("damping", "N*s/m", "N·s/m", "N*s/m, N*s/mm", (1, 0, -1, 0))
RATE = Kind("rate", "1/s", "1/s", "1/s, Hz", (0, 0, -1, 0))
RATE_SQUARED = Kind("squared rate", "1/s^2", "1/s²", "1/s^2", (0, 0, -2, 0))
NUMBER = Kind("number", "", "", "no unit")

_PREFIXES = {"": 1.0, "k": 1e3, "M": 1e6, "G": 1e9, "c": 1e-2, "m": 1e-3, "u": 1e-6,
             "µ": 1e-6, "μ": 1e-6, "n": 1e-9, "d": 1e-1}
# Base symbols: factor to SI and dimension; `prefixed` ones take the SI prefixes above.
_BASE: dict[str, tuple[float, Dimension, bool]] = {
    "g": (1e-3, (1, 0, 0, 0), True),
    "t": (1e3, (1, 0, 0, 0), False),
    "m": (1.0, (0, 1, 0, 0), True),
    "s": (1.0, (0, 0, 1, 0), True),
    "min": (60.0, (0, 0, 1, 0), False),
    "h": (3600.0, (0, 0, 1, 0), False),
    "rad": (1.0, (0, 0, 0, 1), True),
    "deg": (math.pi / 180, (0, 0, 0, 1), False),
    "°": (math.pi / 180, (0, 0, 0, 1), False),
    "rev": (2 * math.pi, (0, 0, 0, 1), False),
    "turn": (2 * math.pi, (0, 0, 0, 1), False),
    "N": (1.0, (1, 1, -2, 0), True),
    "J": (1.0, (1, 2, -2, 0), True),
    "W": (1.0, (1, 2, -3, 0), True),
    "Hz": (1.0, (0, 0, -1, 0), True),
}
_ALIASES = {"degree": "deg", "degrees": "deg", "radian": "rad", "radians": "rad",
            "sec": "s", "second": "s", "seconds": "s", "meter": "m", "meters": "m",
            "metre": "m", "metres": "m", "gram": "g", "grams": "g", "kilogram": "kg",
            "kilograms": "kg", "newton": "N", "newtons": "N", "rpm": "rev/min",
            "Nm": "N*m", "Nmm": "N*mm", "kgm": "kg*m", "mNm": "mN*m", "kNm": "kN*m"}
_GLUED_PRODUCTS = {"Nms": "N*m*s", "Nmms": "N*mm*s"}  # damping: N·m·s/rad
_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")
_FACTOR = r"([^\s*/^]+?)(?:\^\(?(-?\d+)\)?|\*\*(-?\d+)|(-?\d+))?$"  # compiled on first use
_GLUED = r"^(k?g|N|kN|mN)(m|mm|cm)(\^?\d*)$"  # "kgm^2", "Nm": glued products


def _symbol(token: str) -> tuple[float, Dimension] | None:
    """The factor and dimension of one symbol ("mm", "kN", "deg"), or None."""
    token = _ALIASES.get(token, token)
    if token in _BASE:
        factor, dimension, _ = _BASE[token]
        return factor, dimension
    for prefix, scale in _PREFIXES.items():
        if prefix and token.startswith(prefix) and token[len(prefix):] in _BASE:
            factor, dimension, prefixed = _BASE[token[len(prefix):]]
            if prefixed:
                return scale * factor, dimension
    return None


def parse_unit(text: str) -> tuple[float, Dimension] | None:
    """The factor to SI and the dimension of a unit expression, or None if unknown.

    Reads products ("*", "·", "⋅", " "), one or more "/" and powers ("^2", "**2", "²").
    """
    text = _ALIASES.get(text.strip(), text.strip())
    text = text.translate(_SUPERSCRIPTS).replace("·", "*").replace("⋅", "*").replace("**", "^")
    text = re.sub(r"\s*\*\s*|\s+", "*", re.sub(r"\s*/\s*", "/", text))
    if not text:
        return 1.0, (0, 0, 0, 0)
    factor, dimension = 1.0, [0, 0, 0, 0]
    for index, group in enumerate(text.split("/")):
        sign = 1 if index == 0 else -1
        for token in group.split("*"):
            parsed = _power(token)
            if parsed is None:
                return None
            scale, dims = parsed
            factor *= scale**sign
            dimension = [a + sign * b for a, b in zip(dimension, dims, strict=True)]
    return factor, tuple(dimension)  # type: ignore[return-value]


def _power(token: str) -> tuple[float, Dimension] | None:
    """One factor with an optional power ("m^2", "s2", "cm^2"), glued forms expanded."""
    if token == "1":
        return 1.0, (0, 0, 0, 0)
    if token in _GLUED_PRODUCTS:
        return parse_unit(_GLUED_PRODUCTS[token])
    glued = re.match(_GLUED, token)
    if glued is not None and _symbol(token) is None:
        first, second, power = glued.groups()
        head, tail = _power(first), _power(second + power)
        if head is None or tail is None:
            return None
        return head[0] * tail[0], tuple(a + b for a, b in zip(head[1], tail[1], strict=True))  # type: ignore[return-value]
    match = re.match(_FACTOR, token)
    if match is None:
        return None
    base = match.group(1)
    exponent = next((int(g) for g in match.groups()[1:] if g is not None), 1)
    symbol = _symbol(base)
    if symbol is None:
        symbol = _symbol(token)  # a symbol ending in a digit would be misread as a power
        exponent = 1
        if symbol is None:
            return None
    factor, dims = symbol
    return factor**exponent, tuple(d * exponent for d in dims)  # type: ignore[return-value]


@cache
def registry() -> pint.UnitRegistry:
    """The one pint UnitRegistry, created on first use (no cache on disk)."""
    import pint

    return pint.UnitRegistry()


def to_si(number: float, unit: str, kind: Kind, what: str) -> float:
    """Convert `number unit` to the SI unit of `kind`.

    Args:
        number: the magnitude the user wrote.
        unit: the unit the user wrote after it ("deg", "mm", "N*m").
        kind: the kind of value expected there.
        what: names the value in messages ("--q of joint 'elbow'").

    Returns:
        The value in the SI unit of `kind`.

    Raises:
        InputError: unknown unit, or a unit of another dimension.
    """
    parsed = parse_unit(unit)
    if parsed is not None:
        factor, dimension = parsed
        if dimension != kind.dimension:
            raise _wrong_kind(number, unit, kind, what)
        return number * factor
    return _pint_to_si(number, unit, kind, what)


def _wrong_kind(number: float, unit: str, kind: Kind, what: str) -> InputError:
    return InputError(f"{what}: '{number:g} {unit}' is not {kind.article} {kind.name}",
                      f"give {kind.article} {kind.name} in {kind.examples}")


def _pint_to_si(number: float, unit: str, kind: Kind, what: str) -> float:
    """The fallback for units the table does not know (lbf*ft, inch …)."""
    import pint

    ureg = registry()
    try:
        quantity = ureg.Quantity(number, unit)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as exc:
        raise InputError(f"{what}: unknown unit '{unit}'", f"use {kind.examples}") from exc
    except Exception as exc:  # pint raises assorted errors on malformed unit strings
        raise InputError(f"{what}: cannot read the unit '{unit}'", f"use {kind.examples}") from exc
    target = kind.si or "dimensionless"
    if not quantity.is_compatible_with(target):
        raise _wrong_kind(number, unit, kind, what)
    return float(quantity.to(target).magnitude)
