"""Solids from triangles: mass properties, convex hulls, primitive shapes.

- `fill`: volume, centroid and inertia at unit density of the volume a closed,
  outward-wound surface bounds, by the divergence theorem over the tetrahedra the
  triangles make with a reference point inside the bounding box (exact for the
  polyhedron, up to rounding).
- `hull`: the convex hull (Qhull, through coal, the collision library Pinocchio loads):
  its fill, face planes and diagonal. Input that spans no volume is refused before
  Qhull sees it.
- `box`, `cylinder`, `sphere`: URDF primitives as closed triangle surfaces.
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np

FLAT = 1e-9  # a point set thinner than this fraction of its extent spans no volume
THIN = 1e-3  # thinner than this, scipy's Qhull (coal's crashes the process on thin sets)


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


def fill(triangles: np.ndarray) -> Fill:
    """The mass properties at unit density of the volume an outward-wound closed surface
    bounds (negative volume when it is wound inward)."""
    corners = triangles.reshape(-1, 3)
    reference = (corners.max(0) + corners.min(0)) / 2
    a, b, c = (triangles[:, k] - reference for k in range(3))
    six = np.einsum("ij,ij->i", a, np.cross(b, c))  # six times each tetrahedron's volume
    volume = six.sum() / 6
    total = a + b + c
    centroid = (six @ total) / (24 * volume)
    weighted = six[:, None] * total
    second = weighted.T @ total
    for x in (a, b, c):
        second += (six[:, None] * x).T @ x
    second = second / 120 - volume * np.outer(centroid, centroid)  # about the centroid
    return Fill(float(volume), centroid + reference, _inertia(second))


def _inertia(second: np.ndarray) -> np.ndarray:
    """The inertia tensor of a second moment ∫ r rᵀ dV, symmetric to the last bit."""
    inertia = np.trace(second) * np.eye(3) - second
    return (inertia + inertia.T) / 2


def hull(points: np.ndarray) -> tuple[Fill, np.ndarray, np.ndarray, float] | None:
    """The convex hull of points: its fill, outward face normals and offsets (n·x ≤ d
    inside) and the diagonal of its bounding box; None when the points span no volume."""
    if len(points) < 4 or not np.isfinite(points).all():
        return None
    low, high = points.min(0), points.max(0)
    centre, extent = (high + low) / 2, np.float64(np.max(high - low))
    if not 1e-50 < extent < 1e50:  # beyond, a hull's moments (extent⁵) leave float64
        return None
    unit = (points - centre) / extent  # Qhull on coordinates of order one
    spread = np.linalg.svd(unit - unit.mean(0), compute_uv=False)
    thinness = spread[-1] / spread[0]
    if not thinness > FLAT:
        return None
    found = _qhull(unit) if thinness >= THIN else _scipy_hull(unit)
    if found is None:
        return None
    shape, corners, normals, offsets = found
    volume = float(shape.volume * extent**3)
    if not volume > 1e-15:
        return None
    placed = corners * extent + centre
    return (Fill(volume, shape.centroid * extent + centre, shape.inertia * extent**5),
            normals, offsets * extent + normals @ centre,
            float(np.linalg.norm(placed.max(0) - placed.min(0))))


Hull = tuple[Fill, np.ndarray, np.ndarray, np.ndarray]


def _qhull(unit: np.ndarray) -> Hull | None:
    """The hull of points that span a volume and are not thin: its fill, corners, outward
    normals and offsets (n·x ≤ d inside). Qhull through coal, which also integrates the
    hull; or scipy's Qhull when coal's hull cannot hold the result (coal keeps at most
    255 neighbours per corner). Qhull's precision reports are off ("Pp"): coal turns
    a report into a crash, and a report does not change the hull Qhull builds."""
    cloud = coal.StdVec_Vec3s()
    cloud.extend(unit)
    try:
        shape = coal.ConvexBase.convexHull(cloud, True, "Qt Pp")
    except RuntimeError:
        return _scipy_hull(unit)
    corners = np.array(shape.points(), dtype=float).reshape(-1, 3)
    normals = np.array(shape.normals(), dtype=float).reshape(-1, 3)
    offsets = -np.array(shape.offsets(), dtype=float).reshape(-1)
    volume = float(shape.computeVolume())
    centroid = np.array(shape.computeCOM(), dtype=float)
    inertia = np.array(shape.computeMomentofInertiaRelatedToCOM(), dtype=float)
    return Fill(volume, centroid, (inertia + inertia.T) / 2), corners, normals, offsets


def _scipy_hull(unit: np.ndarray) -> Hull | None:
    """scipy's Qhull, which reports its failures as exceptions (thin sets, coal's
    neighbour limit); None when it finds no volume."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        found = ConvexHull(unit)
    except (QhullError, ValueError):
        return None
    normals = found.equations[:, :3]
    triangles = unit[found.simplices]
    winding = np.einsum("ij,ij->i", np.cross(triangles[:, 1] - triangles[:, 0],
                                             triangles[:, 2] - triangles[:, 0]), normals)
    triangles[winding < 0] = triangles[winding < 0][:, ::-1]  # outward, as the normals
    return fill(triangles), unit[found.vertices], normals, -found.equations[:, 3]


def box(size: tuple[float, ...]) -> np.ndarray:
    """A box centred on the origin: 12 outward triangles."""
    half = np.asarray(size, dtype=float) / 2
    corner = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4),
             (1, 5, 7, 3)]
    return corner[np.array([(q[0], q[1], q[2]) for q in quads]
                           + [(q[0], q[2], q[3]) for q in quads])]


def cylinder(radius: float, length: float, sections: int = 64) -> np.ndarray:
    """A prism on a regular polygon of `sections` sides (a vertex on +x), its axis z,
    centred on the origin: outward triangles."""
    angle = np.arange(sections) * (2 * np.pi / sections)
    ring = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=1)
    nxt = np.roll(ring, -1, axis=0)
    top, bottom = length / 2, -length / 2

    def lift(xy: np.ndarray, z: float) -> np.ndarray:
        return np.column_stack([xy, np.full(len(xy), z)])

    zero = np.zeros((sections, 2))
    sides = [np.stack([lift(ring, bottom), lift(nxt, bottom), lift(nxt, top)], axis=1),
             np.stack([lift(ring, bottom), lift(nxt, top), lift(ring, top)], axis=1),
             np.stack([lift(zero, top), lift(ring, top), lift(nxt, top)], axis=1),
             np.stack([lift(zero, bottom), lift(nxt, bottom), lift(ring, bottom)], axis=1)]
    return np.concatenate(sides)


def sphere(radius: float, subdivisions: int = 3) -> np.ndarray:
    """An icosphere: an icosahedron whose triangles are split in four `subdivisions`
    times, every corner pushed out to the radius; outward triangles."""
    phi = (1 + np.sqrt(5)) / 2
    points = np.array([[-1, phi, 0], [1, phi, 0], [-1, -phi, 0], [1, -phi, 0],
                       [0, -1, phi], [0, 1, phi], [0, -1, -phi], [0, 1, -phi],
                       [phi, 0, -1], [phi, 0, 1], [-phi, 0, -1], [-phi, 0, 1]], dtype=float)
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9),
             (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2),
             (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
             (8, 6, 7), (9, 8, 1)]
    triangles = points[np.array(faces)]
    triangles /= np.linalg.norm(triangles, axis=2, keepdims=True)
    for _ in range(subdivisions):
        a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
        ab, bc, ca = ((a + b) / 2, (b + c) / 2, (c + a) / 2)
        triangles = np.concatenate([np.stack(t, axis=1) for t in
                                    ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
        triangles /= np.linalg.norm(triangles, axis=2, keepdims=True)
    return triangles * radius
