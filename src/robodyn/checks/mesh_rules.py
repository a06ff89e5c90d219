"""The mesh geometry rules: what a link's <inertial> is judged against its mesh body.

`metrics` gives the numbers (the calibration script `benchmarks/mesh_calibration.py`
surveys them over example-robot-data); `judge` turns them into at most one finding per
link, the first that applies: G004 (the mesh's units), G001 (centre of mass), G005
(density), G007 (another link's tensor), G006 (the tensor about the link origin), G002
(the tensor's size), G003 (its axes).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TypedDict

import numpy as np

from robodyn.checks.context import Target
from robodyn.checks.mesh_body import MeshBody
from robodyn.description.records import Link
from robodyn.findings import Finding

MESH_RULES = ("S013", "G001", "G002", "G003", "G004", "G005", "G006", "G007")
TRACE_RATIO = 30.0  # the tensor's trace may differ from the mesh's by this factor
COM_MARGIN = 0.02  # [m]; and COM_FRACTION of the hull's diagonal, whichever is more
COM_FRACTION = 0.5
SIZE_RATIO = 100.0  # mesh extent / inertia-equivalent box edge: a scale mistake beyond
DENSITY_RANGE = (10.0, 30_000.0)  # [kg/m³] of mass / mesh volume
FIT = 0.1  # a hypothesis fits when its tensor is this close to the URDF's (relative)
MISFIT = 0.5  # and the URDF tensor is at least this far from the mesh's own
ANISOTROPY = 4.0  # a mesh whose moments differ this much has a definite long axis
AXES_RATIO = 3.0  # the URDF's moment about it may exceed that about the broad axis so much


class Metrics(TypedDict):
    """What `metrics` measures of a link's mesh body against its <inertial>: the mass
    [kg], both tensors row by row [kg·m²], ratios of traces, sizes and moments, relative
    tensor distances, the COM's distance outside the hull [m] (and over the hull's
    diagonal [m]), the density [kg/m³], the best axis swap and its fit."""

    mass: float
    given: list[float]
    mesh: list[float]
    hull_trace_ratio: float
    solid: bool
    trace_ratio: float
    distance: float
    origin_fit: float
    origin_shift: float
    outside: float
    outside_rel: float
    diagonal: float
    density: float
    size_ratio: float
    anisotropy: float
    axes_ratio: float
    swap_fit: float
    swap: str


def distance(a: np.ndarray, b: np.ndarray) -> float:
    """Relative distance of two tensors: ‖a − b‖ / max(‖a‖, ‖b‖) (0 equal, ≤ √2)."""
    scale = max(np.linalg.norm(a), np.linalg.norm(b))
    return float(np.linalg.norm(a - b) / scale) if scale > 0 else 0.0


def metrics(body: MeshBody, mass: float, given: np.ndarray, com: np.ndarray) -> Metrics:
    """The numbers the rules judge (and the calibration script surveys)."""
    own = body.tensor(mass)
    about_origin = own + mass * (com @ com * np.eye(3) - np.outer(com, com))
    moments = np.linalg.eigvalsh(given)
    edges = [np.sqrt(max(0.0, 6 * (moments.sum() - 2 * m) / mass)) for m in moments]
    expected_moments, axes = np.linalg.eigh(own)
    long_axis, broad_axis = axes[:, 0], axes[:, -1]
    swap_fit, swap = _best_swap(given, own)
    return {
        "mass": mass, "given": given.ravel().tolist(), "mesh": own.ravel().tolist(),
        "hull_trace_ratio": float(np.trace(given) / np.trace(body.hull.tensor(mass))),
        "solid": body.solid is not None, "trace_ratio": float(np.trace(given) / np.trace(own)),
        "distance": distance(given, own), "origin_fit": distance(given, about_origin),
        "origin_shift": distance(about_origin, own),
        "outside": body.outside(com), "outside_rel": body.outside(com) / body.diagonal,
        "diagonal": body.diagonal, "density": mass / body.volume,
        "size_ratio": float(max(body.extents) / max(max(edges), 1e-12)),
        "anisotropy": float(expected_moments[-1] / max(expected_moments[0], 1e-300)),
        "axes_ratio": float((long_axis @ given @ long_axis)
                            / max(broad_axis @ given @ broad_axis, 1e-300)),
        "swap_fit": swap_fit, "swap": swap,
    }


_SWAPS = {"x and y": (1, 0, 2), "y and z": (0, 2, 1), "x and z": (2, 1, 0),
          "x→y→z→x": (2, 0, 1), "x→z→y→x": (1, 2, 0)}


def _best_swap(given: np.ndarray, own: np.ndarray) -> tuple[float, str]:
    """The axis permutation that brings the given tensor closest to the mesh's."""
    fits = {name: distance(given[np.ix_(order, order)], own) for name, order in _SWAPS.items()}
    best = min(fits, key=fits.__getitem__)
    return fits[best], best



Bodies = dict[str, tuple[MeshBody, np.ndarray, np.ndarray]]


def judge(target: Target, link: Link, body: MeshBody, given: np.ndarray, com: np.ndarray,
          bodies: Bodies) -> Iterator[Finding]:
    """At most one finding for a link's mesh body: the first rule that applies.

    Args:
        given: the link's inertia tensor about its centre of mass, link axes [kg·m²].
        com: its centre of mass [m]; bodies: every judged link's (body, given, com).
    """
    assert link.inertial is not None
    mass = link.inertial.mass
    found = metrics(body, mass, given, com)
    for rule in (_scale, _centre, _density, _other_body, _about_origin, _size, _axes):
        finding = rule(target, link, body, found, bodies)
        if finding is not None:
            yield finding
            return


def _tensor(matrix: np.ndarray) -> str:
    """'ixx=… iyy=… izz=… ixy=… ixz=… iyz=… kg·m²'."""
    values = (matrix[0, 0], matrix[1, 1], matrix[2, 2], matrix[0, 1], matrix[0, 2],
              matrix[1, 2])
    names = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
    noise = 1e-9 * max(abs(v) for v in values)  # rounding in the mesh's mass properties
    return " ".join(f"{n}={(0.0 if abs(v) <= noise else v) + 0.0:.4g}"
                    for n, v in zip(names, values, strict=True)) + " kg·m²"


def _finding(target: Target, rule: str, link: Link, message: str, hint: str) -> Finding:
    assert link.inertial is not None
    return target.finding(rule, link.name, f"link '{link.name}': {message}", hint,
                          link.inertial.line)


def _mesh_tensor(found: Metrics) -> str:
    return _tensor(np.reshape(found["mesh"], (3, 3)))


def _scale(target: Target, link: Link, body: MeshBody, found: Metrics,
           bodies: Bodies) -> Finding | None:
    """G004: a mesh 1000× too large (millimetres, no scale) or too small (scaled twice)."""
    low, high = DENSITY_RANGE
    size, density = found["size_ratio"], found["density"]
    span = " × ".join(f"{v:.3g}" for v in body.extents)
    if size > SIZE_RATIO and density < low and low <= density * 1e9 <= high:
        return _finding(target, "G004", link, f"its {body.what} spans {span} m, "
                        f"{size:.3g}× the body its inertia describes, and its "
                        f"{found['mass']:g} kg fill it at {density:.3g} kg/m³: the mesh "
                        "reads as millimetres with no scale",
                        'add scale="0.001 0.001 0.001" to its <mesh>')
    if size < 1 / SIZE_RATIO and density > high and low <= density * 1e-9 <= high:
        return _finding(target, "G004", link, f"its {body.what} spans {span} m, "
                        f"1/{1 / size:.3g} of the body its inertia describes, and its "
                        f"{found['mass']:g} kg fill it at {density:.3g} kg/m³: the mesh is "
                        "scaled down 1000× twice (a scale of 0.001 on a mesh in metres?)",
                        "remove the scale, or check the mesh's units")
    return None


def _centre(target: Target, link: Link, body: MeshBody, found: Metrics,
            bodies: Bodies) -> Finding | None:
    """G001: the centre of mass outside the mesh's convex hull, beyond the margin."""
    margin = max(COM_MARGIN, COM_FRACTION * body.diagonal)
    if found["outside"] <= margin:
        return None
    assert link.inertial is not None
    com = ", ".join(f"{v:g}" for v in link.inertial.origin.xyz)
    centroid = ", ".join(f"{v + 0.0:.3g}" for v in np.where(
        abs(body.fill.centroid) < 1e-9 * body.diagonal, 0.0, body.fill.centroid))
    return _finding(target, "G001", link, f"its centre of mass ({com}) m lies "
                    f"{found['outside']:.3g} m outside the convex hull of its {body.what}, "
                    f"whose diagonal is {body.diagonal:.3g} m (the mesh's centroid is at "
                    f"{centroid} m)", "check the <inertial> origin: it is the centre of "
                    "mass in the link frame")


def _density(target: Target, link: Link, body: MeshBody, found: Metrics,
             bodies: Bodies) -> Finding | None:
    """G005: mass / mesh volume outside the band of real parts."""
    low, high = DENSITY_RANGE
    if low <= found["density"] <= high:
        return None
    return _finding(target, "G005", link, f"its {found['mass']:g} kg in the "
                    f"{body.volume:.3g} m³ of its {body.what} is {found['density']:.3g} "
                    f"kg/m³, outside {low:g}–{high:g} kg/m³",
                    "check the mass, and the mesh's scale and units")


def _other_body(target: Target, link: Link, body: MeshBody, found: Metrics,
                bodies: Bodies) -> Finding | None:
    """G007: a tensor that fits another link's mesh, not its own."""
    if found["distance"] <= MISFIT:
        return None
    given, own = np.reshape(found["given"], (3, 3)), np.reshape(found["mesh"], (3, 3))
    for name, (other, _, _) in bodies.items():
        if name == link.name:
            continue
        other_link = target.description.link(name)
        assert other_link.inertial is not None
        for mass in (other_link.inertial.mass, found["mass"]):
            theirs = other.tensor(mass)
            if distance(given, theirs) < FIT and distance(theirs, own) > MISFIT:
                return _finding(
                    target, "G007", link, f"its inertia ({_tensor(given)}) is that of "
                    f"link '{name}''s {other.role} mesh at {mass:g} kg, not of its own "
                    f"{body.what}, which gives {_tensor(own)}",
                    f"give the link its own inertia (copied from '{name}'?)")
    return None


def _about_origin(target: Target, link: Link, body: MeshBody, found: Metrics,
                  bodies: Bodies) -> Finding | None:
    """G006: a tensor about the link origin instead of the centre of mass."""
    if not (found["origin_fit"] < FIT and found["distance"] > MISFIT
            and found["origin_shift"] > MISFIT):
        return None
    return _finding(target, "G006", link, "its inertia is its mesh's about the link frame's "
                    f"origin, not about the centre of mass (relative difference "
                    f"{found['origin_fit']:.2g}, against {found['distance']:.2g} about the "
                    f"centre of mass): about its centre of mass the {body.what} gives "
                    f"{_mesh_tensor(found)}", "give the inertia about the centre of mass "
                    "(subtract m(|c|²I − c cᵀ), c the <inertial> origin)")


def _size(target: Target, link: Link, body: MeshBody, found: Metrics,
          bodies: Bodies) -> Finding | None:
    """G002: a tensor far larger or smaller than the mesh's (hull too, for solids)."""
    ratios = [found["trace_ratio"], found["hull_trace_ratio"]]
    ratio = min(ratios, key=lambda r: abs(np.log(r)) if r > 0 else np.inf)
    if 1 / TRACE_RATIO <= ratio <= TRACE_RATIO:
        return None
    given = np.reshape(found["given"], (3, 3))
    return _finding(target, "G002", link, f"its inertia (trace {np.trace(given):.3g} kg·m²) "
                    f"is {found['trace_ratio']:.3g}× that of its {body.what} filled with its "
                    f"{found['mass']:g} kg ({found['density']:.3g} kg/m³), which gives "
                    f"{_mesh_tensor(found)}",
                    "recompute the inertia from the part's CAD, or check its units")


def _axes(target: Target, link: Link, body: MeshBody, found: Metrics,
          bodies: Bodies) -> Finding | None:
    """G003: the tensor in other axes: it fits the mesh's with two axes swapped, or it
    turns most easily about the mesh's broad axis."""
    if found["swap_fit"] < FIT and found["distance"] > MISFIT:
        return _finding(target, "G003", link, f"its inertia fits its {body.what} with "
                        f"axes {found['swap']} exchanged (relative difference "
                        f"{found['swap_fit']:.2g}, against {found['distance']:.2g} as "
                        f"written): the tensor is in other axes; the mesh gives "
                        f"{_mesh_tensor(found)}", "express the inertia in the link's "
                        "axes (or give the <inertial> rpy that turns it)")
    if found["anisotropy"] >= ANISOTROPY and found["axes_ratio"] > AXES_RATIO:
        return _finding(target, "G003", link, f"about the long axis of its {body.what} its "
                        f"inertia is {found['axes_ratio']:.3g}× its inertia about the mesh's "
                        "broad axis: the principal axes are swapped; the mesh gives "
                        f"{_mesh_tensor(found)}", "express the inertia in the link's axes "
                        "(or give the <inertial> rpy that turns it)")
    return None
