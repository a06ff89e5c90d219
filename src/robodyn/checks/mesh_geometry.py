"""Geometry from meshes: do a link's mass properties fit the meshes its URDF names?

Every `<mesh>` is resolved (S011 not found, S012 refused); for links of at least
`min_mass` with a valid, plausible `<inertial>` whose collision (else visual) shapes
include a mesh, the meshes are read and taken as one uniform body of the link's mass
(`mesh_body`), and compared with the `<inertial>`: units of the mesh (G004), centre
of mass (G001), density (G005), the inertia tensor (G002, G006 about the wrong point,
G007 the tensor of another link) and its axes (G003). One finding per link, the first
of these that applies. Meshes are read only when a link qualifies.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from robodyn.checks.context import Target
from robodyn.checks.inertia import check_inertia
from robodyn.checks.mesh_body import MeshBody, MeshProblem, mesh_body, mesh_shapes
from robodyn.checks.mesh_rules import MESH_RULES, Metrics, judge, metrics
from robodyn.checks.options import CheckOptions
from robodyn.checks.plausibility import check_plausibility
from robodyn.description.meshes.surface import mesh_file
from robodyn.description.records import Description, Link
from robodyn.findings import Finding

POINT_MASS = 1e-12  # [kg·m²]: a smaller tensor is a point mass (I004), not a shape


def check_meshes(target: Target) -> Iterator[Finding]:
    """S011–S013 and G001–G007 for mesh-based links."""
    description = target.description
    if description.packages is None:
        return
    yield from _mesh_files(target)
    if not any(target.wants(code) for code in MESH_RULES):
        return
    bodies: dict[str, tuple[MeshBody, np.ndarray, np.ndarray]] = {}
    unreadable: set[str] = set()
    for link in description.links:
        reading = _reading(target, link, unreadable)
        if isinstance(reading, Finding):
            yield reading
        elif reading is not None:
            bodies[link.name] = reading
    for name, (body, given, com) in bodies.items():
        yield from judge(target, description.link(name), body, given, com, bodies)


def _mesh_files(target: Target) -> Iterator[Finding]:
    """S011/S012: every mesh of every link resolved (nothing is read)."""
    description = target.description
    for link in description.links:
        for shape in link.geometries:
            if shape.shape != "mesh":
                continue
            try:
                mesh_file(shape.filename, description.packages)
            except MeshProblem as problem:
                yield target.finding(problem.rule, link.name, f"link '{link.name}': "
                                     f"{problem.message}", problem.hint, shape.line)


def _qualifies(target: Target, link: Link) -> bool:
    inertial = link.inertial
    return bool(inertial is not None and inertial.mass >= target.options.min_mass
                and link.name not in target.flagged and np.isfinite(inertial.inertia).all()
                and np.trace(inertial.tensor()) > POINT_MASS)


def _reading(target: Target, link: Link, unreadable: set[str]
             ) -> tuple[MeshBody, np.ndarray, np.ndarray] | Finding | None:
    """(body, tensor [kg·m²] in link axes about the CoM, CoM [m]) of a qualifying link,
    an S013 finding, or None."""
    shapes = mesh_shapes(link)
    if shapes is None or not _qualifies(target, link):
        return None
    try:
        body = mesh_body(shapes, target.description.packages)
    except MeshProblem as problem:
        if problem.rule != "S013" or problem.message in unreadable:
            return None  # S011/S012 are reported for every mesh already
        unreadable.add(problem.message)
        return target.finding("S013", link.name, f"link '{link.name}': {problem.message}",
                              problem.hint, shapes[0].line)
    if body is None:
        return None
    assert link.inertial is not None
    rotation = link.inertial.origin.rotation()
    return body, rotation @ link.inertial.tensor() @ rotation.T, np.asarray(
        link.inertial.origin.xyz, dtype=float)


def measure(description: Description) -> Iterator[tuple[Link, Metrics]]:
    """Every qualifying link's metrics, with default options (calibration)."""
    target = Target(description.path, description, None, CheckOptions())
    with np.errstate(all="ignore"):
        list(check_inertia(target)) + list(check_plausibility(target))  # marks flagged links
    for link in description.links:
        reading = _reading(target, link, set())
        if isinstance(reading, tuple):
            assert link.inertial is not None
            yield link, metrics(reading[0], link.inertial.mass, reading[1], reading[2])
