"""The solid a link's meshes make: volume, centroid, inertia, convex hull (link frame).

A link's collision shapes are taken, else its visual ones; meshes are read (`io.meshes`),
scaled by their `scale`, placed by their `<origin>` and joined with any boxes,
cylinders and spheres of the same role. When every part is watertight the solid is
used; otherwise (the rule for COLLADA files: 4 of 257 in example-robot-data are
watertight) its convex hull. trimesh computes the mass properties of either.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from robodyn.description import Geometry, Link, Pose
from robodyn.io.meshes import MeshProblem, file_key, mesh_file, read_mesh
from robodyn.io.packages import PackageResolver

MAX_BODIES = 4096
_BODIES: dict[tuple, MeshBody | None] = {}


@dataclass(frozen=True)
class Fill:
    """A volume's mass properties at unit density: volume [m³], centroid [m], inertia
    about the centroid [m⁵] (link axes)."""

    volume: float
    centroid: np.ndarray
    inertia: np.ndarray

    def tensor(self, mass: float, about: np.ndarray | None = None) -> np.ndarray:
        """The inertia [kg·m²] of this volume filled uniformly with `mass` [kg], about its
        centroid or about a point [m] (parallel axis theorem), link axes."""
        tensor = self.inertia * (mass / self.volume)
        if about is None:
            return tensor
        d = self.centroid - about
        return tensor + mass * (d @ d * np.eye(3) - np.outer(d, d))


@dataclass
class MeshBody:
    """A link's shapes as one body, in the link frame.

    Attributes:
        role: "collision" or "visual".
        files: the mesh filenames as written.
        solid: the watertight solid, or None when a part is not watertight.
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

    Bodies are cached for the run by their files and placements: robot variants that
    share a link share its body.

    Raises:
        MeshProblem: a mesh that cannot be found, may not be read, or cannot be read.
    """
    files = [mesh_file(s.filename, packages) if s.shape == "mesh" else None for s in shapes]
    key = tuple((s.role, s.shape, s.size, s.origin, None if f is None else file_key(f))
                for s, f in zip(shapes, files, strict=True))
    if key not in _BODIES:
        if len(_BODIES) > MAX_BODIES:
            _BODIES.clear()
        _BODIES[key] = _body(shapes, files)
    return _BODIES[key]


def _body(shapes: list[Geometry], files: list[Path | None]) -> MeshBody | None:
    import trimesh

    parts = [_part(shape, file) for shape, file in zip(shapes, files, strict=True)]
    meshes = [mesh for mesh, _ in parts]
    joined: Any = trimesh.util.concatenate(meshes) if len(meshes) > 1 else meshes[0]
    hull = _hull(np.asarray(joined.vertices, dtype=float))
    if hull is None:
        return None
    solid = None
    if all(watertight and mesh.volume > 0 for mesh, watertight in parts) \
            and joined.volume > 1e-15:
        solid = _fill(joined)
    fill, normals, offsets, diagonal = hull
    return MeshBody(shapes[0].role, [s.filename for s in shapes if s.filename], solid,
                    fill, np.asarray(joined.extents, dtype=float), diagonal, normals, offsets)


def _hull(points: np.ndarray) -> tuple[Fill, np.ndarray, np.ndarray, float] | None:
    """The convex hull (scipy's qhull): its fill, face normals and offsets, diagonal [m];
    None when the points span no volume."""
    from scipy.spatial import ConvexHull, QhullError
    from trimesh.triangles import mass_properties

    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError):
        return None
    if not hull.volume > 1e-15:
        return None
    normals, offsets = hull.equations[:, :3], -hull.equations[:, 3]
    triangles = points[hull.simplices]
    winding = np.einsum("ij,ij->i", np.cross(triangles[:, 1] - triangles[:, 0],
                                             triangles[:, 2] - triangles[:, 0]), normals)
    triangles[winding < 0] = triangles[winding < 0][:, ::-1]  # outward, as the normals
    properties = mass_properties(triangles)
    fill = Fill(float(properties.volume), np.asarray(properties.center_mass, dtype=float),
                np.asarray(properties.inertia, dtype=float))
    corners = points[hull.vertices]
    return fill, normals, offsets, float(np.linalg.norm(corners.max(0) - corners.min(0)))


def _fill(mesh: Any) -> Fill:
    return Fill(float(mesh.volume), np.asarray(mesh.center_mass, dtype=float),
                np.asarray(mesh.moment_inertia, dtype=float))


def _part(shape: Geometry, file: Path | None) -> tuple[Any, bool]:
    """One shape as a trimesh in the link frame, and whether it is watertight."""
    import trimesh

    watertight = True
    if file is not None:
        mesh, watertight = read_mesh(file, shape.filename)
        scale = np.eye(4)
        scale[:3, :3] = np.diag(shape.size)
        mesh.apply_transform(scale)
    elif shape.shape == "box":
        mesh = trimesh.creation.box(shape.size)
    elif shape.shape == "cylinder":
        mesh = trimesh.creation.cylinder(radius=shape.size[0], height=shape.size[1],
                                         sections=64)
    else:
        mesh = trimesh.creation.icosphere(subdivisions=3, radius=shape.size[0])
    mesh.apply_transform(_matrix(shape.origin))
    return mesh, watertight


def _matrix(pose: Pose) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, :3] = pose.rotation()
    matrix[:3, 3] = pose.xyz
    return matrix


__all__ = ["Fill", "MeshBody", "MeshProblem", "mesh_body", "mesh_shapes"]
