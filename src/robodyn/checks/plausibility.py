"""Units and plausibility: do the numbers read as SI values of a real robot?

Each link is compared with the uniform box that has its mass and principal moments:
sides a² = 6 (J2 + J3 − J1) / m and so on, density m / (a b c). Real links (hollow
castings with motors inside) give 10–30 000 kg/m³ on the example-robot-data corpus;
numbers far outside read as a unit mistake, and the message says which one fits.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pinocchio as pin

from robodyn.checks.context import Target
from robodyn.checks.inertia import principal_moments
from robodyn.description.records import Link
from robodyn.findings import Finding

TYPICAL = (200.0, 10000.0)  # the density a corrected value should reach to be the answer
#: unit mistake → the factor correcting it changes the box density by (tried in this order)
READINGS = {"kg·mm²": 1e9, "g and g·m²": 1e-3, "g": 1000 ** -2.5}
THIN = 0.05  # a box thinner than this (smallest over largest side) is a plate: a flat tensor
MAX_OFFSET = 5.0  # [m] a joint or centre-of-mass offset longer than this reads as mm
MAX_EXTENT = 20.0  # [m] a robot larger than this reads as mm


def box_of(mass: float, moments: np.ndarray) -> tuple[float, float, float] | None:
    """Sides [m] of the uniform box with this mass and principal moments, or None."""
    j1, j2, j3 = moments
    squares = [6 * (j2 + j3 - j1) / mass, 6 * (j1 + j3 - j2) / mass, 6 * (j1 + j2 - j3) / mass]
    if min(squares) <= 0:
        return None
    return tuple(math.sqrt(s) for s in squares)  # type: ignore[return-value]


def box_equivalent(link: Link) -> tuple[tuple[float, float, float], float] | None:
    """Sides [m] and density [kg/m³] of the uniform box with a link's mass and principal
    moments; None without one (a negative moment, or the triangle inequality broken)."""
    assert link.inertial is not None
    moments = principal_moments(link)
    if moments[0] < 0 or link.inertial.mass <= 0:
        return None
    box = box_of(link.inertial.mass, moments)
    if box is None:
        return None
    return box, box_density(link.inertial.mass, box)


def box_density(mass: float, box: tuple[float, float, float]) -> float:
    """The density [kg/m³] of a box of this mass [kg] and these sides [m]; inf when the
    box's volume underflows to 0 (sides of 1e-160 m: a point mass, not a number to
    divide by)."""
    volume = box[0] * box[1] * box[2]
    return mass / volume if volume > 0 else math.inf


def _number(value: float) -> str:
    """A density for a message: 3 digits, or "over 1e308" past the largest float."""
    return f"{value:.3g}" if math.isfinite(value) else "over 1e308"


def _typical(density: float) -> bool:
    return TYPICAL[0] <= density <= TYPICAL[1]


def unit_reading(density: float) -> str | None:
    """The unit mistake that brings a box density [kg/m³] into the typical range.

    Returns:
        "kg·mm²" (the inertia is 10⁶ too large), "g and g·m²" (mass and inertia are
        10³ too large), "g" (the mass alone is 10³ too large), or None.
    """
    for reading, factor in READINGS.items():
        if _typical(density * factor):
            return reading
    return None


def _is_placeholder(link: Link) -> bool:
    """An isotropic tensor of 1 or a power of ten with no products: a placeholder."""
    assert link.inertial is not None
    ixx, ixy, ixz, iyy, iyz, izz = link.inertial.inertia
    if ixy or ixz or iyz or not (ixx == iyy == izz) or ixx <= 0:
        return False
    exponent = math.log10(ixx)
    return abs(exponent - round(exponent)) < 1e-9


def check_plausibility(target: Target) -> Iterator[Finding]:
    """U001–U006."""
    for link in target.description.links:
        if link.inertial is not None and link.inertial.mass >= target.options.min_mass:
            yield from _density(target, link)
    yield from _reused_tensors(target)
    yield from _millimetres(target)


def _density(target: Target, link: Link) -> Iterator[Finding]:
    """U001/U002/U003/U005 from the box-equivalent density of one link."""
    assert link.inertial is not None
    mass, line = link.inertial.mass, link.inertial.line
    equivalent = box_equivalent(link)
    if equivalent is None:
        return
    box, density = equivalent
    moments = principal_moments(link)
    low, high = target.options.density_range
    if low <= density <= high:
        return
    sides = " × ".join(f"{s:.3g}" for s in sorted(box, reverse=True))
    facts = (f"{target.where(link)} '{link.name}': {mass:g} kg with principal moments "
             f"{moments[0]:.3g}, {moments[1]:.3g}, {moments[2]:.3g} kg·m² is a uniform box of "
             f"{sides} m at {_number(density)} kg/m³")
    side = (mass / 1000.0) ** (1 / 3)
    plausible = f"about {mass * side**2 / 6:.2g} kg·m² per axis (a {side:.2g} m cube of 1000 kg/m³)"
    if _is_placeholder(link):
        yield target.finding(
            "U005", link.name, f"{facts}: the isotropic {link.inertial.inertia[0]:g} kg·m² "
            "tensor looks like a placeholder", f"use the link's real inertia; for its mass, "
            f"{plausible}", line)
    elif (reading := unit_reading(density)) == "kg·mm²":
        yield target.finding(
            "U003", link.name, f"{facts}: the inertia reads as kg·mm² (divided by 10⁶ it gives "
            f"{density * 1e9:.3g} kg/m³)", "convert the inertia to kg·m²: divide by 1e6",
            line)
    elif reading is not None and (objection := grams_objection(link, box)) is None:
        both = reading == "g and g·m²"
        corrected = density * READINGS[reading]
        yield target.finding(
            "U002", link.name, f"{facts}: the mass reads as grams ({mass / 1000:g} kg"
            f"{' with the inertia in g·m²' if both else ''} gives {corrected:.3g} kg/m³)",
            "write the mass in kg" + (" and the inertia in kg·m²" if both else ""), line)
    elif reading is not None and objection is not None:
        yield target.finding(
            "U001", link.name, f"{facts}, outside {low:g}–{high:g} kg/m³: {objection}",
            f"recompute the inertia of the solid part; for {mass:g} kg, {plausible}", line)
    else:
        judgement = "far too small" if density > high else "far too large"
        yield target.finding(
            "U001", link.name, f"{facts}, outside {low:g}–{high:g} kg/m³: the inertia is "
            f"{judgement} for the mass", f"check mass and inertia; for {mass:g} kg, "
            f"{plausible}", line)


def grams_objection(link: Link, box: tuple[float, float, float]) -> str | None:
    """Why a link whose box density [kg/m³] would become typical with the mass in grams
    does not read as grams, for U001's message; None when nothing argues against it.

    A thin tensor (the box thinner than THIN of its length: a plate, J1 + J2 ≈ J3, or a
    rod, J1 ≈ 0) inflates the density whatever the units; a mass under 1 "g" is lighter than any
    robot link, so the inertia is too small rather than the mass too large; a mass that
    is a power of ten is a placeholder, not a weighing.
    """
    assert link.inertial is not None
    mass = link.inertial.mass
    sides = sorted(box)
    if sides[0] < THIN * sides[2]:
        shape = "rod's (J1 ≈ 0)" if sides[1] < THIN * sides[2] else "plate's (J1 + J2 ≈ J3)"
        return (f"the tensor is a thin {shape}, not the mass in grams: its box is "
                f"{sides[0]:.3g} m thick, {sides[0] / sides[2]:.2g} of its length, and so "
                "thin a tensor inflates the density in any unit")
    if mass < 1:
        return (f"the inertia is far too small for the mass; it does not read as grams "
                f"({mass:g} g would be lighter than any robot link)")
    if abs(math.log10(mass) - round(math.log10(mass))) < 1e-12:
        return (f"the inertia is far too small for the mass; a mass of exactly {mass:g} "
                "kg is a placeholder, not a weighing in grams")
    return None


def _reused_tensors(target: Target) -> Iterator[Finding]:
    """U006: the same non-zero tensor on links whose masses differ by more than 1 %."""
    first: dict[tuple[float, ...], Link] = {}
    for link in target.description.links:
        if link.inertial is None or not any(link.inertial.inertia):
            continue
        key = link.inertial.inertia
        if key not in first:
            first[key] = link
            continue
        other = first[key]
        assert other.inertial is not None
        mass, other_mass = link.inertial.mass, other.inertial.mass
        if abs(mass - other_mass) > 0.01 * max(mass, other_mass):
            yield target.finding(
                "U006", link.name, f"link '{link.name}' ({mass:g} kg) has the same inertia "
                f"tensor as link '{other.name}' ({other_mass:g} kg), "
                f"{_line(target, other.inertial.line)}: a copied placeholder?",
                "give each link the inertia of its own shape and mass", link.inertial.line)


def _line(target: Target, line: int | None) -> str:
    """'line 12' of a URDF; 'leg.xacro:12' or an expansion line of a xacro file."""
    found = target.description.locate(line)
    return f"line {line}" if found.kind == "urdf" else f"at {target.description.where(line)}"


def _millimetres(target: Target) -> Iterator[Finding]:
    """U004: offsets longer than 5 m, or a robot larger than 20 m, read as millimetres."""
    flagged = False
    for joint in target.description.joints:
        length = float(np.linalg.norm(joint.origin.xyz))
        if length > MAX_OFFSET:
            flagged = True
            yield target.finding(
                "U004", joint.name, f"joint '{joint.name}' is {length:g} m from its parent "
                f"link's origin: the offset reads as millimetres ({length / 1000:g} m)",
                "write lengths in metres: divide by 1000", joint.line)
    for link in target.description.links:
        if link.inertial is None:
            continue
        length = float(np.linalg.norm(link.inertial.origin.xyz))
        if length > MAX_OFFSET:
            flagged = True
            yield target.finding(
                "U004", link.name, f"link '{link.name}': its centre of mass is {length:g} m "
                f"from the link origin: reads as millimetres ({length / 1000:g} m)",
                "write lengths in metres: divide by 1000", link.inertial.line)
    if not flagged and target.robot is not None:
        extent = _extent(target)
        if extent > MAX_EXTENT:
            yield target.finding(
                "U004", None, f"the robot spans {extent:g} m at q = 0: its lengths read as "
                f"millimetres ({extent / 1000:g} m)", "write lengths in metres")


def _extent(target: Target) -> float:
    """The largest distance of any frame from the world origin at the neutral pose [m]."""
    assert target.robot is not None
    model, data = target.robot.model, target.robot.data
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    return max(float(np.linalg.norm(frame.translation)) for frame in data.oMf)
