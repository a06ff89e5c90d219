"""The solid a link's meshes make: volume, centroid, inertia, convex hull (link frame).

A link's collision shapes are taken, else its visual ones; meshes are read
(`description.meshes.surface`), scaled by their `scale`, placed by their `<origin>` and
joined with any boxes, cylinders and spheres of the same role. When every part is closed
(`meshes.closed`) and bounds a positive volume the solid is used; otherwise its convex
hull. `solids` computes the mass properties of either.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robodyn.checks import solids
from robodyn.checks.solids import Fill
from robodyn.description.meshes.surface import (
    MeshProblem,
    content_key,
    mesh_file,
    read_mesh,
    vertices,
)
from robodyn.description.packages import PackageResolver
from robodyn.description.records import Geometry, Link

MAX_BODIES = 4096
_BODIES: dict[tuple, MeshBody | None] = {}


@dataclass
class MeshBody:
    """A link's shapes as one body, in the link frame.

    Attributes:
        role: "collision" or "visual".
        files: the mesh filenames as written.
        solid: the solid, or None when a part is not closed (`meshes.closed`).
        hull: the convex hull.
        extents: of the axis-aligned bounding box [m]; diagonal: the hull's [m].
        normals, offsets: the hull's faces, n·x ≤ d inside.
    """

    role: str
    files: list[str]
    solid: Fill | None
    hull: Fill
    extents: np.ndarray
    diagonal: float
    normals: np.ndarray
    offsets: np.ndarray

    @property
    def fill(self) -> Fill:
        """The solid when there is one, else the hull."""
        return self.solid or self.hull

    @property
    def volume(self) -> float:
        """[m³] of `fill`."""
        return self.fill.volume

    def tensor(self, mass: float, about: np.ndarray | None = None) -> np.ndarray:
        """`fill`'s inertia [kg·m²] at `mass` [kg] (see `Fill.tensor`)."""
        return self.fill.tensor(mass, about)

    def outside(self, point: np.ndarray) -> float:
        """How far a point [m] lies outside the convex hull (≤ 0 inside) [m].

        The largest distance past a face plane: exact when the nearest feature is a
        face, never more than the true distance.
        """
        return float(np.max(self.normals @ point - self.offsets))

    @property
    def what(self) -> str:
        """'collision mesh link1.stl (solid)' for messages."""
        names = ", ".join(Path(f).name for f in self.files[:2]) + (" …" * (len(self.files) > 2))
        return (f"{self.role} mesh{'es' * (len(self.files) > 1)} {names} "
                f"({'solid' if self.solid else 'convex hull'})")


def mesh_shapes(link: Link) -> list[Geometry] | None:
    """The collision shapes, else the visual ones, when at least one is a mesh."""
    for role in ("collision", "visual"):
        shapes = [g for g in link.geometries if g.role == role]
        if shapes:
            return shapes if any(g.shape == "mesh" for g in shapes) else None
    return None


def mesh_body(shapes: list[Geometry], packages: PackageResolver) -> MeshBody | None:
    """The body the shapes make, or None when it has no volume (a flat or empty mesh).

    Bodies are cached for the run by their files' names and contents and placements:
    robot variants that share a link share its body.

    Raises:
        MeshProblem: a mesh that cannot be found, may not be read, or cannot be read.
    """
    files = [mesh_file(s.filename, packages) if s.shape == "mesh" else None for s in shapes]
    key = tuple((s.role, s.shape, s.size, s.origin, s.filename,
                 None if f is None else content_key(f))
                for s, f in zip(shapes, files, strict=True))
    if key not in _BODIES:
        if len(_BODIES) > MAX_BODIES:
            _BODIES.clear()
        _BODIES[key] = _body(shapes, files)
    return _BODIES[key]


def _body(shapes: list[Geometry], files: list[Path | None]) -> MeshBody | None:
    parts = [_part(shape, file) for shape, file in zip(shapes, files, strict=True)]
    joined = np.concatenate([triangles for triangles, _, _ in parts])
    corners = np.concatenate([points for _, _, points in parts])
    hull = solids.hull(corners)
    if hull is None:
        return None
    solid = None
    if all(closed for _, closed, _ in parts):
        fills = [solids.fill(triangles) for triangles, _, _ in parts]
        if all(f.volume > 0 for f in fills):
            whole = solids.fill(joined) if len(parts) > 1 else fills[0]
            solid = whole if whole.volume > 1e-15 else None
    fill, normals, offsets, diagonal = hull
    return MeshBody(shapes[0].role, [s.filename for s in shapes if s.filename], solid,
                    fill, corners.max(0) - corners.min(0), diagonal, normals, offsets)


def _part(shape: Geometry, file: Path | None) -> tuple[np.ndarray, bool, np.ndarray]:
    """One shape's triangles in the link frame [m], whether they are closed, and their
    distinct corners."""
    if file is not None:
        surface = read_mesh(file, shape.filename)
        scale = np.asarray(shape.size, dtype=float)
        triangles, closed, points = surface.triangles, surface.closed, surface.points
        if (scale != 1).any():
            triangles, points = triangles * scale, points * scale
        if np.prod(scale) < 0:
            triangles = triangles[:, ::-1]  # a mirroring scale turns the winding inside out
    else:
        if shape.shape == "box":
            triangles = solids.box(shape.size)
        elif shape.shape == "cylinder":
            triangles = solids.cylinder(shape.size[0], shape.size[1])
        else:
            triangles = solids.sphere(shape.size[0])
        closed, points = True, vertices(triangles)[0]
    if shape.origin.xyz == (0.0, 0.0, 0.0) and shape.origin.rpy == (0.0, 0.0, 0.0):
        return triangles, closed, points  # read-only arrays of the cache: nobody writes
    rotation, offset = shape.origin.rotation(), np.asarray(shape.origin.xyz, dtype=float)
    return triangles @ rotation.T + offset, closed, points @ rotation.T + offset


__all__ = ["Fill", "MeshBody", "MeshProblem", "mesh_body", "mesh_shapes"]
