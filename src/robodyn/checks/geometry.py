"""Geometry: do a link's mass properties fit its collision (or visual) shapes?

Only links whose shapes are all primitives (box, cylinder, sphere) are judged; meshes
are not read. The shapes are taken as one uniform solid of the link's mass.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from robodyn.checks.context import Target
from robodyn.description.records import Geometry, Link
from robodyn.findings import Finding

INERTIA_RATIO = 10.0  # the link's and the shapes' inertia may differ by this factor
COM_MARGIN = 0.02  # [m] the centre of mass may stand this far outside the shapes
ANISOTROPY = 2.0  # a shape this much longer than wide has a definite long axis


def _shapes(link: Link) -> list[Geometry] | None:
    """The collision shapes, else the visual ones; None if any is a mesh or none exist."""
    for role in ("collision", "visual"):
        shapes = [g for g in link.geometries if g.role == role]
        if shapes:
            return None if any(g.shape == "mesh" for g in shapes) else shapes
    return None


def _volume_and_inertia(shape: Geometry) -> tuple[float, np.ndarray, np.ndarray]:
    """Volume [m³], half extents along its own axes [m], unit-density inertia [m⁵]."""
    if shape.shape == "box":
        x, y, z = shape.size
        volume = x * y * z
        inertia = volume / 12 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])
        return volume, np.array([x, y, z]) / 2, inertia
    if shape.shape == "cylinder":
        r, length = shape.size
        volume = math.pi * r * r * length
        side = volume * (3 * r * r + length * length) / 12
        return volume, np.array([r, r, length / 2]), np.diag([side, side, volume * r * r / 2])
    (r,) = shape.size
    volume = 4 / 3 * math.pi * r * r * r  # r**3 raises OverflowError past 1e103
    return volume, np.array([r, r, r]), np.eye(3) * 0.4 * volume * r * r


@dataclass(frozen=True)
class Filled:
    """A link's shapes filled uniformly with its mass.

    Attributes:
        role: "collision" or "visual", the shapes used.
        kind: what they are, for messages ("cylinder", "2 shapes").
        tensor: their inertia about the link's centre of mass, link-frame axes [kg·m²].
        density: the uniform density that gives the link's mass [kg/m³].
        low, high: their bounding box in the link frame [m].
        overlapping: whether the bounding boxes of two shapes overlap (then the sum of
            their inertias counts the shared volume twice).
    """

    role: str
    kind: str
    tensor: np.ndarray
    density: float
    low: np.ndarray
    high: np.ndarray
    overlapping: bool


def filled_inertia(target: Target, link: Link) -> Filled | None:
    """The inertia of a link's shapes filled uniformly with its mass, about its centre of
    mass (the `<inertial>` origin); None without an `<inertial>`, shapes or volume.

    G002 judges a link's tensor against this, and `robodyn fix` writes it when G002
    finds the given one far off: the one place shapes become an inertia.
    """
    shapes = _shapes(link)
    if link.inertial is None or not shapes:
        return None
    parts = []
    for shape in shapes:
        volume, half, inertia = _volume_and_inertia(shape)
        rotation = shape.origin.rotation()
        centre = np.asarray(shape.origin.xyz)
        extent = np.abs(rotation) @ half
        parts.append((volume, centre, centre - extent, centre + extent,
                      rotation @ inertia @ rotation.T))
    total = sum(p[0] for p in parts)
    if total <= 0:
        return None
    density = link.inertial.mass / total
    com = np.asarray(link.inertial.origin.xyz)
    tensor = np.zeros((3, 3))
    for volume, centre, _, _, inertia in parts:
        offset = centre - com
        tensor += density * (inertia + volume * (offset @ offset * np.eye(3)
                                                 - np.outer(offset, offset)))
    overlapping = any(np.all(a[2] < b[3]) and np.all(b[2] < a[3])
                      for i, a in enumerate(parts) for b in parts[i + 1:])
    kind = shapes[0].shape if len(shapes) == 1 else f"{len(shapes)} shapes"
    return Filled(shapes[0].role, kind, tensor, density, np.min([p[2] for p in parts], axis=0),
                  np.max([p[3] for p in parts], axis=0), overlapping)


def check_geometry(target: Target) -> Iterator[Finding]:
    """G001–G003 for links with primitive shapes and a valid, plausible <inertial>."""
    for link in target.description.links:
        if (link.inertial is None or link.inertial.mass < target.options.min_mass
                or not any(link.inertial.inertia) or link.name in target.flagged):
            continue
        filled = filled_inertia(target, link)
        if filled is not None:
            yield from _link_geometry(target, link, filled)


def _link_geometry(target: Target, link: Link, filled: Filled) -> Iterator[Finding]:
    assert link.inertial is not None
    mass, line = link.inertial.mass, link.inertial.line
    com = np.asarray(link.inertial.origin.xyz)
    low, high = filled.low, filled.high
    margin = np.maximum(0.25 * (high - low), COM_MARGIN)
    outside = np.maximum(low - margin - com, com - high - margin).max()
    if outside > 0:
        yield target.finding(
            "G001", link.name, f"link '{link.name}': its centre of mass "
            f"({', '.join(f'{v:g}' for v in com)}) m lies {outside:.3g} m outside its "
            f"{filled.role} shapes (bounds {', '.join(f'{v:.3g}' for v in low)} to "
            f"{', '.join(f'{v:.3g}' for v in high)} m)",
            "check the <inertial> origin: it is the centre of mass in the link frame", line)
        return
    rotation = link.inertial.origin.rotation()
    given = rotation @ link.inertial.tensor() @ rotation.T
    expected = filled.tensor
    ratio = np.trace(given) / np.trace(expected)
    if not 1 / INERTIA_RATIO <= ratio <= INERTIA_RATIO:
        yield target.finding(
            "G002", link.name, f"link '{link.name}': its inertia (trace {np.trace(given):.3g} "
            f"kg·m²) is {ratio:.3g}× that of its {filled.role} shapes filled uniformly "
            f"with its {mass:g} kg ({filled.density:.3g} kg/m³, trace "
            f"{np.trace(expected):.3g} kg·m²)",
            "recompute the inertia from the part's CAD, or check its units", line)
        return
    shapes = _shapes(link)
    if shapes is not None and len(shapes) == 1:
        yield from _axes(target, link, shapes[0], given, expected)


def _axes(target: Target, link: Link, shape: Geometry, given: np.ndarray,
          expected: np.ndarray) -> Iterator[Finding]:
    """G003: the shape's long axis must not carry the link's largest moment."""
    moments, axes = np.linalg.eigh(expected)
    if moments[-1] < ANISOTROPY * moments[0]:
        return
    long_axis, broad_axis = axes[:, 0], axes[:, -1]
    about_long = long_axis @ given @ long_axis
    about_broad = broad_axis @ given @ broad_axis
    if about_long > about_broad:
        assert link.inertial is not None
        axis = ", ".join(f"{v:.2g}" for v in long_axis)
        yield target.finding(
            "G003", link.name, f"link '{link.name}': about the long axis ({axis}) of its "
            f"{shape.shape} its inertia is {about_long:.3g} kg·m², more than the "
            f"{about_broad:.3g} kg·m² about the shape's broad axis: the principal axes are "
            "swapped", "rotate the inertia (the <inertial> rpy) or swap ixx/iyy/izz to match "
            "the part", link.inertial.line)
