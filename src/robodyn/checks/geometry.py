"""Geometry: do a link's mass properties fit its collision (or visual) shapes?

Only links whose shapes are all primitives (box, cylinder, sphere) are judged; meshes
are not read. The shapes are taken as one uniform solid of the link's mass.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from robodyn.checks.context import Target
from robodyn.description import Geometry, Link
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
    volume = 4 / 3 * math.pi * r**3
    return volume, np.array([r, r, r]), np.eye(3) * 0.4 * volume * r * r


def check_geometry(target: Target) -> Iterator[Finding]:
    """G001–G003 for links with primitive shapes and a valid, plausible <inertial>."""
    for link in target.description.links:
        shapes = _shapes(link)
        if (link.inertial is None or link.inertial.mass < target.options.min_mass
                or not any(link.inertial.inertia) or not shapes
                or link.name in target.flagged):
            continue
        yield from _link_geometry(target, link, shapes)


def _link_geometry(target: Target, link: Link, shapes: list[Geometry]) -> Iterator[Finding]:
    assert link.inertial is not None
    mass, line = link.inertial.mass, link.inertial.line
    com = np.asarray(link.inertial.origin.xyz)
    parts = []
    for shape in shapes:
        volume, half, inertia = _volume_and_inertia(shape)
        rotation = shape.origin.rotation()
        parts.append((volume, np.asarray(shape.origin.xyz), rotation, half,
                      rotation @ inertia @ rotation.T))
    total = sum(p[0] for p in parts)
    if total <= 0:
        return
    low = np.min([c - np.abs(r) @ h for _, c, r, h, _ in parts], axis=0)
    high = np.max([c + np.abs(r) @ h for _, c, r, h, _ in parts], axis=0)
    margin = np.maximum(0.25 * (high - low), COM_MARGIN)
    outside = np.maximum(low - margin - com, com - high - margin).max()
    if outside > 0:
        yield target.finding(
            "G001", link.name, f"link '{link.name}': its centre of mass "
            f"({', '.join(f'{v:g}' for v in com)}) m lies {outside:.3g} m outside its "
            f"{shapes[0].role} shapes (bounds {', '.join(f'{v:.3g}' for v in low)} to "
            f"{', '.join(f'{v:.3g}' for v in high)} m)",
            "check the <inertial> origin: it is the centre of mass in the link frame", line)
        return
    density = mass / total
    shapes_inertia = np.zeros((3, 3))
    for volume, centre, _, _, inertia in parts:
        offset = centre - com
        shapes_inertia += density * (inertia + volume * (offset @ offset * np.eye(3)
                                                         - np.outer(offset, offset)))
    rotation = link.inertial.origin.rotation()
    given = rotation @ link.inertial.tensor() @ rotation.T
    ratio = np.trace(given) / np.trace(shapes_inertia)
    if not 1 / INERTIA_RATIO <= ratio <= INERTIA_RATIO:
        yield target.finding(
            "G002", link.name, f"link '{link.name}': its inertia (trace {np.trace(given):.3g} "
            f"kg·m²) is {ratio:.3g}× that of its {shapes[0].role} shapes filled uniformly "
            f"with its {mass:g} kg ({density:.3g} kg/m³, trace {np.trace(shapes_inertia):.3g} "
            "kg·m²)", "recompute the inertia from the part's CAD, or check its units", line)
        return
    if len(parts) == 1:
        yield from _axes(target, link, shapes[0], given, shapes_inertia)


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
