"""The solid a link's shapes make: which shapes are taken, and the volume, centroid,
inertia, extents and hull of boxes, cylinders and OBJ cubes (placed, rotated, mirrored,
left open) against the closed forms of boxes and polygonal prisms."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from robodyn.checks import solids
from robodyn.checks.mesh_body import mesh_body, mesh_shapes
from robodyn.description.load import load_description
from robodyn.description.records import Geometry, Link, Pose


def _box(size, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0), role="collision") -> Geometry:
    return Geometry(role, "box", tuple(size), Pose(tuple(xyz), tuple(rpy)))


def _mesh(name: str, role: str = "collision") -> Geometry:
    return Geometry(role, "mesh", (1.0, 1.0, 1.0), Pose(), name)


def _box_inertia(mass: float, size) -> np.ndarray:  # type: ignore[no-untyped-def]
    a, b, c = size
    return mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def _shift(mass: float, d) -> np.ndarray:  # type: ignore[no-untyped-def]
    d = np.asarray(d, dtype=float)
    return mass * (d @ d * np.eye(3) - np.outer(d, d))


def test_collision_shapes_are_taken_else_visual_ones_when_one_is_a_mesh():
    """Collision shapes win when there are any, but only count with a mesh among them;
    visual ones are taken when there is no collision shape; no shape, no mesh body."""
    mesh, box = _mesh("a.stl"), _box((1, 1, 1))
    visual_mesh = _mesh("v.stl", "visual")
    assert mesh_shapes(Link("l", None, (visual_mesh, mesh, box))) == [mesh, box]
    assert mesh_shapes(Link("l", None, (visual_mesh, box))) is None
    assert mesh_shapes(Link("l", None, (visual_mesh, _box((1, 1, 1), role="visual")))) == [
        visual_mesh, _box((1, 1, 1), role="visual")]
    assert mesh_shapes(Link("l", None, ())) is None


def test_two_boxes_make_one_solid_with_their_combined_mass_properties():
    """A 0.2 × 0.1 × 0.1 box at x = 0.1 and a 0.1 m cube at x = −0.15: volume, centroid
    and the inertia (mass shared by volume, parallel axes) of the two; extents of both;
    the hull, which fills the 0.1 m gap, is the 0.4 m long box."""
    sizes, centres = [(0.2, 0.1, 0.1), (0.1, 0.1, 0.1)], [(0.1, 0, 0), (-0.15, 0, 0)]
    body = mesh_body([_box(s, c) for s, c in zip(sizes, centres, strict=True)], None)
    assert body is not None and body.solid is not None and body.fill is body.solid
    volumes = [math.prod(s) for s in sizes]
    assert body.volume == pytest.approx(sum(volumes))
    centroid = sum(v * np.array(c) for v, c in zip(volumes, centres, strict=True)) / sum(volumes)
    np.testing.assert_allclose(body.fill.centroid, centroid, atol=1e-12)
    mass = 3.0
    expected = sum(_box_inertia(mass * v / sum(volumes), s)
                   + _shift(mass * v / sum(volumes), np.array(c) - centroid)
                   for v, s, c in zip(volumes, sizes, centres, strict=True))
    np.testing.assert_allclose(body.tensor(mass), expected, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(body.tensor(mass, about=np.zeros(3)),
                               expected + _shift(mass, centroid), rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(body.extents, [0.4, 0.1, 0.1], atol=1e-12)
    assert body.diagonal == pytest.approx(math.sqrt(0.4**2 + 0.1**2 + 0.1**2))
    assert body.hull.volume == pytest.approx(0.4 * 0.1 * 0.1)  # the gap filled


def test_a_rotated_box_turns_its_extents_and_tensor():
    """A box turned a quarter turn about z: its x and y extents and moments exchange."""
    body = mesh_body([_box((0.3, 0.1, 0.05), rpy=(0, 0, math.pi / 2))], None)
    assert body is not None
    np.testing.assert_allclose(body.extents, [0.1, 0.3, 0.05], atol=1e-12)
    turned = _box_inertia(2.0, (0.1, 0.3, 0.05))
    np.testing.assert_allclose(body.tensor(2.0), turned, rtol=1e-9, atol=1e-14)


def test_a_cylinder_is_its_64_sided_prism():
    """Radius 0.05, length 0.2: the prism on a regular 64-gon, volume (n/2) r² sin(2π/n) L,
    moment about its axis that of the polygon; centred on its origin."""
    r, length, n = 0.05, 0.2, 64
    body = mesh_body([Geometry("collision", "cylinder", (r, length), Pose((0, 0, 0.3)))],
                     None)
    assert body is not None
    area = n / 2 * r * r * math.sin(2 * math.pi / n)
    assert body.volume == pytest.approx(area * length, rel=1e-12)
    np.testing.assert_allclose(body.fill.centroid, [0, 0, 0.3], atol=1e-12)
    # a regular n-gon's polar moment per area: r²/6 · (2 + cos(2π/n))
    polar = r * r / 6 * (2 + math.cos(2 * math.pi / n))
    assert body.tensor(1.0)[2, 2] == pytest.approx(polar, rel=1e-9)
    assert body.tensor(1.0)[0, 0] == pytest.approx(polar / 2 + length**2 / 12, rel=1e-9)


def _obj(path: Path, triangles: np.ndarray) -> None:
    """An OBJ file of the triangles (every corner written, once per triangle)."""
    lines = [f"v {x:.17g} {y:.17g} {z:.17g}" for x, y, z in triangles.reshape(-1, 3)]
    lines += [f"f {3 * i + 1} {3 * i + 2} {3 * i + 3}" for i in range(len(triangles))]
    path.write_text("\n".join(lines) + "\n")


def _urdf(tmp_path: Path, meshes: str) -> Link:
    """The link of a one-link URDF in tmp_path whose collision shapes are `meshes`."""
    path = tmp_path / "r.urdf"
    path.write_text(f'<robot name="r"><link name="l">{meshes}</link></robot>')
    return load_description(str(path)).link("l")


def test_a_mirroring_scale_keeps_an_obj_cube_solid(tmp_path):
    """A 0.1 m cube centred at x = 0.2 with scale (−2, 1, 1): a solid (not the hull) of
    volume 0.2·0.1·0.1, centred at x = −0.4, its winding turned back outward."""
    _obj(tmp_path / "cube.obj", solids.box((0.1, 0.1, 0.1)) + np.array([0.2, 0, 0]))
    link = _urdf(tmp_path, '<collision><geometry><mesh filename="cube.obj" '
                 'scale="-2 1 1"/></geometry></collision>')
    shapes = mesh_shapes(link)
    assert shapes is not None
    description = load_description(str(tmp_path / "r.urdf"))
    body = mesh_body(shapes, description.packages)
    assert body is not None and body.solid is not None
    assert body.volume == pytest.approx(0.2 * 0.1 * 0.1)
    np.testing.assert_allclose(body.fill.centroid, [-0.4, 0, 0], atol=1e-12)
    np.testing.assert_allclose(body.tensor(1.0), _box_inertia(1.0, (0.2, 0.1, 0.1)),
                               rtol=1e-9, atol=1e-15)
    assert body.what == "collision mesh cube.obj (solid)"


def test_an_open_mesh_is_judged_by_its_hull_and_bodies_are_cached(tmp_path):
    """A cube with its top two triangles missing is not closed: no solid, the hull (the
    whole cube) stands in; the same shapes give the same body object again; `outside`
    is the distance past the nearest face plane."""
    cube = solids.box((0.1, 0.1, 0.1))
    top = cube.reshape(-1, 3)[:, 2].reshape(-1, 3).min(1) > 0  # triangles with z > 0
    _obj(tmp_path / "open.obj", cube[~top])
    _obj(tmp_path / "b.obj", cube)
    _obj(tmp_path / "c.obj", cube)
    link = _urdf(tmp_path, "".join(
        f'<collision><geometry><mesh filename="{n}.obj"/></geometry></collision>'
        for n in ("open", "b", "c")))
    packages = load_description(str(tmp_path / "r.urdf")).packages
    shapes = mesh_shapes(link)
    assert shapes is not None
    body = mesh_body(shapes, packages)
    assert body is not None and body.solid is None and body.fill is body.hull
    assert body.volume == pytest.approx(0.1**3)
    assert body.what == "collision meshes open.obj, b.obj … (convex hull)"
    assert mesh_body(list(shapes), packages) is body
    assert body.outside(np.array([0.0, 0.0, 0.25])) == pytest.approx(0.2)
    assert body.outside(np.zeros(3)) == pytest.approx(-0.05)


def test_a_flat_mesh_has_no_body(tmp_path):
    """Two triangles of a square in z = 0 bound no volume: no body."""
    square = np.array([[[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 0, 0], [1, 1, 0], [0, 1, 0]]],
                      dtype=float) * 0.1
    _obj(tmp_path / "flat.obj", square)
    link = _urdf(tmp_path, '<collision><geometry><mesh filename="flat.obj"/></geometry>'
                 '</collision>')
    shapes = mesh_shapes(link)
    assert shapes is not None
    assert mesh_body(shapes, load_description(str(tmp_path / "r.urdf")).packages) is None
