"""Physical units at the edges: the one pint registry and the SI unit of every quantity.

Inside robodyn every float is SI. pint is imported only when a value carries a unit, so
a calculation given plain numbers never pays for it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cache
from typing import Any

from robodyn.errors import InputError


@dataclass(frozen=True)
class Kind:
    """A physical kind of value and its SI unit.

    Attributes:
        name: what it is called in messages ("angle", "torque").
        si: the SI unit, pint-parsable and ASCII ("rad", "N*m", "m/s^2").
        pretty: the same unit for tables ("rad", "N·m", "m/s²").
        examples: units a user may write, for messages.
    """

    name: str
    si: str
    pretty: str
    examples: str

    @property
    def article(self) -> str:
        """'a' or 'an', for messages."""
        return "an" if self.name[0] in "aeiou" else "a"


ANGLE = Kind("angle", "rad", "rad", "rad, deg")
LENGTH = Kind("length", "m", "m", "m, mm")
ANGULAR_VELOCITY = Kind("angular velocity", "rad/s", "rad/s", "rad/s, deg/s")
VELOCITY = Kind("velocity", "m/s", "m/s", "m/s, mm/s")
ANGULAR_ACCELERATION = Kind(
    "angular acceleration", "rad/s^2", "rad/s²", "rad/s^2, deg/s^2"
)
ACCELERATION = Kind("acceleration", "m/s^2", "m/s²", "m/s^2, mm/s^2")
TORQUE = Kind("torque", "N*m", "N·m", "N*m, mN*m")
FORCE = Kind("force", "N", "N", "N, kN")
MASS = Kind("mass", "kg", "kg", "kg, g")
INERTIA = Kind("moment of inertia", "kg*m^2", "kg·m²", "kg*m^2")
POWER = Kind("power", "W", "W", "W, kW")
NUMBER = Kind("number", "", "", "no unit")


def cache_dir() -> str:
    """The folder robodyn caches parsed files in: $ROBODYN_CACHE_DIR, else XDG's."""
    explicit = os.environ.get("ROBODYN_CACHE_DIR")
    if explicit:
        return explicit
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "robodyn")


@cache
def registry() -> Any:
    """The one pint UnitRegistry, created on first use (its definitions cached on disk)."""
    import pint

    folder = os.path.join(cache_dir(), "pint")
    try:
        os.makedirs(folder, exist_ok=True)
        return pint.UnitRegistry(cache_folder=folder)
    except OSError:
        return pint.UnitRegistry()


def to_si(number: float, unit: str, kind: Kind, what: str) -> float:
    """Convert `number unit` to the SI unit of `kind`.

    Args:
        number: the magnitude the user wrote.
        unit: the unit the user wrote after it ("deg", "mm", "N*m").
        kind: the kind of value expected there.
        what: names the value in messages ("q of joint 'elbow'").

    Returns:
        The value in the SI unit of `kind`.

    Raises:
        InputError: unknown unit, or a unit of another dimension.
    """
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
        raise InputError(
            f"{what}: '{number:g} {unit}' is not {kind.article} {kind.name}",
            f"give {kind.article} {kind.name} in {kind.examples}",
        )
    return float(quantity.to(target).magnitude)
