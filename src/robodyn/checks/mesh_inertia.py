"""A link's inertia from its meshes: the solid its collision (else visual) meshes bound,
filled uniformly with the link's URDF mass (`robodyn fix --from-meshes`, and the prior
identification uses where a URDF's inertia is a placeholder)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robodyn.checks.mesh_body import mesh_body, mesh_shapes
from robodyn.description.meshes.intersection import self_intersection
from robodyn.description.meshes.surface import (
    MeshProblem,
    content_key,
    mesh_file,
    read_mesh,
)
from robodyn.description.packages import PackageResolver
from robodyn.description.records import Description, Geometry, Inertial, Link, Pose

MAX_CROSSINGS = 4096  # meshes whose self-intersection verdict is kept for the run
_CROSSINGS: dict[tuple, tuple[int, int] | None] = {}


def inertia_from_meshes(description: Description, link: Link,
                        packages: PackageResolver | None = None) -> Inertial | str:
    """The link's mass properties from its meshes, or why there are none.

    The mass is the URDF's; the centre of mass is the solid's centroid [m] and the tensor
    [kg·m²] is about it, in the link's axes (rpy 0). Refused (a reason, one line): no
    <inertial> or no positive mass, no mesh, a mesh missing or unreadable, a surface that
    is not closed (an open or non-manifold mesh bounds no volume), a mesh whose
    triangles cross each other (self-intersecting: it bounds no single solid, and its
    overlap would count twice), or no volume.
    `packages` finds the meshes (default the description's own resolver, else one for
    its file).
    """
    if link.inertial is None or not link.inertial.mass > 0:
        return "it has no <inertial> with a positive mass to fill its mesh with"
    shapes = mesh_shapes(link)
    if shapes is None:
        return "it has no collision or visual mesh"
    try:
        resolver = packages or description.packages or PackageResolver(Path(description.path))
        body = mesh_body(shapes, resolver)
    except MeshProblem as problem:
        return f"its mesh cannot be used: {problem.message}"
    if body is None:
        return f"its {shapes[0].role} mesh bounds no volume (flat or empty)"
    if body.solid is None:
        return (f"its {body.what.replace(' (convex hull)', '')} is not closed (open or "
                "with edges not shared by exactly two triangles), so it bounds no volume")
    crossing = _crossing(shapes, resolver)
    if crossing is not None:
        return crossing
    mass = link.inertial.mass
    tensor = body.solid.tensor(mass)
    entries = (tensor[0, 0], tensor[0, 1], tensor[0, 2], tensor[1, 1], tensor[1, 2],
               tensor[2, 2])
    centroid = tuple(float(v) for v in np.asarray(body.solid.centroid))
    return Inertial(mass, Pose(centroid), tuple(float(v) for v in entries))  # type: ignore[arg-type]


def _crossing(shapes: list[Geometry], resolver: PackageResolver) -> str | None:
    """Why the first self-intersecting mesh among the shapes cannot be filled, or None.
    (The meshes were read by `mesh_body`: their reads are the run's cached ones.)"""
    for shape in shapes:
        if shape.shape != "mesh" or shape.filename is None:
            continue
        path = mesh_file(shape.filename, resolver)
        key = content_key(path)
        if key not in _CROSSINGS:
            if len(_CROSSINGS) > MAX_CROSSINGS:
                _CROSSINGS.clear()
            _CROSSINGS[key] = self_intersection(read_mesh(path, shape.filename).triangles)
        pair = _CROSSINGS[key]
        if pair is not None:
            return (f"its {shape.role} mesh {Path(shape.filename).name} intersects itself "
                    f"(triangles {pair[0] + 1} and {pair[1] + 1} cross), so it bounds no "
                    "single solid (overlapping parts would count twice)")
    return None
