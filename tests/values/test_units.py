"""The everyday units robodyn reads itself agree with pint, the reference."""

from __future__ import annotations

import pytest

from robodyn.errors import InputError
from robodyn.values import units
from robodyn.values.units import parse_unit, to_si

#: (unit as a user writes it, the kind it is, the same unit in pint's spelling)
CASES = [
    ("deg", units.ANGLE, "degree"), ("°", units.ANGLE, "degree"), ("mrad", units.ANGLE, "mrad"),
    ("rev", units.ANGLE, "revolution"), ("mm", units.LENGTH, "mm"), ("cm", units.LENGTH, "cm"),
    ("um", units.LENGTH, "um"), ("deg/s", units.ANGULAR_VELOCITY, "degree/s"),
    ("rpm", units.ANGULAR_VELOCITY, "revolution/minute"),
    ("rad/s²", units.ANGULAR_ACCELERATION, "rad/s**2"),
    ("deg/s^2", units.ANGULAR_ACCELERATION, "degree/s**2"),
    ("mm/s", units.VELOCITY, "mm/s"), ("mm/s^2", units.ACCELERATION, "mm/s**2"),
    ("Nm", units.TORQUE, "N*m"), ("N m", units.TORQUE, "N*m"), ("N·m", units.TORQUE, "N*m"),
    ("mN*m", units.TORQUE, "mN*m"), ("N*mm", units.TORQUE, "N*mm"), ("kN", units.FORCE, "kN"),
    ("g", units.MASS, "g"), ("t", units.MASS, "tonne"), ("kgm^2", units.INERTIA, "kg*m**2"),
    ("kg·m²", units.INERTIA, "kg*m**2"), ("g*cm^2", units.INERTIA, "g*cm**2"),
    ("kg mm^2", units.INERTIA, "kg*mm**2"), ("ms", units.TIME, "ms"),
    ("min", units.TIME, "minute"), ("kW", units.POWER, "kW"),
    ("N·m/rad", units.STIFFNESS, "N*m/rad"), ("Nm/deg", units.STIFFNESS, "N*m/degree"),
    ("N/mm", units.LINEAR_STIFFNESS, "N/mm"), ("N·m·s/rad", units.DAMPING, "N*m*s/rad"),
    ("Nms/rad", units.DAMPING, "N*m*s/rad"), ("N*s/mm", units.LINEAR_DAMPING, "N*s/mm"),
    ("1/s²", units.RATE_SQUARED, "1/s**2"), ("Hz", units.RATE, "Hz"), ("kJ", units.ENERGY, "kJ"),
]


@pytest.fixture(scope="module")
def registry():  # type: ignore[no-untyped-def]
    """One pint registry for the module (each takes ~0.5 s to build)."""
    import pint

    return pint.UnitRegistry()


@pytest.mark.parametrize("unit, kind, pint_unit", CASES, ids=[c[0] for c in CASES])
def test_table_units_equal_pints(registry, unit, kind, pint_unit):
    """Each unit robodyn reads without pint converts exactly as pint converts it."""
    expected = registry.Quantity(2.5, pint_unit).to(kind.si).magnitude
    assert parse_unit(unit) is not None, unit
    assert to_si(2.5, unit, kind, "x") == pytest.approx(expected, rel=1e-14)


def test_unknown_units_fall_back_to_pint():
    """A unit outside the table (lbf·ft) is converted by pint."""
    assert to_si(1.0, "lbf*ft", units.TORQUE, "--tau") == pytest.approx(1.3558179483314, 1e-9)


@pytest.mark.parametrize("unit, kind", [("kg", units.ANGLE), ("deg", units.LENGTH),
                                        ("N", units.TORQUE), ("N*m", units.FORCE),
                                        ("s", units.MASS)])
def test_wrong_kinds_are_refused(unit, kind):
    """A unit of another dimension is an input error naming the kind expected."""
    with pytest.raises(InputError, match=f"is not an? {kind.name}"):
        to_si(1.0, unit, kind, "x")


def test_plain_spellings_never_load_pint():
    """The everyday units do not import pint (it costs ~0.3 s)."""
    import subprocess
    import sys

    code = ("import sys\nfrom robodyn.values.units import to_si, TORQUE, ANGLE\n"
            "to_si(1, 'Nm', TORQUE, 'x'); to_si(1, 'deg', ANGLE, 'x')\n"
            "print('pint' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "False"
