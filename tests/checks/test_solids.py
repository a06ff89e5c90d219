"""Mass properties, convex hulls and primitive shapes (`checks.solids`): against closed
forms, against trimesh's mass properties and scipy's Qhull on the corpus's meshes, and on
point sets that span no volume (None, never a crash: coal's Qhull would take the
process down on them)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.checks import solids
from robodyn.description.meshes.surface import FORMATS, closed, vertices


def test_box_far_from_the_origin_has_the_closed_form_fill():
    """m(b² + c²)/12 … about the centre, at 1 km from the origin (the integration is
    about the bounding box's centre, so the distance costs no digits)."""
    a, b, c = 0.3, 0.2, 0.1
    box = solids.box((a, b, c)) + np.array([1000.0, -2000.0, 500.0])
    fill = solids.fill(box)
    assert fill.volume == pytest.approx(a * b * c, rel=1e-12)
    assert fill.centroid == pytest.approx([1000.0, -2000.0, 500.0], rel=1e-15)
    expected = a * b * c / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    assert fill.inertia == pytest.approx(expected, rel=1e-9, abs=1e-18)
    assert solids.fill(box[:, ::-1]).volume == pytest.approx(-a * b * c)  # wound inward


@pytest.mark.slow
def test_closed_corpus_meshes_fill_as_trimesh_integrates_them(corpus_meshes):
    """Volume, centroid and inertia of every closed STL and OBJ of the corpus against
    trimesh.triangles.mass_properties, to 1e-9 of the mesh's own scale."""
    from trimesh.triangles import mass_properties

    compared = 0
    for path, (_, triangles) in corpus_meshes.items():
        if FORMATS[path.suffix.lower()] == "dae":
            continue
        if not closed(triangles):
            continue
        mine, theirs = solids.fill(triangles), mass_properties(triangles)
        size = float(np.ptp(triangles.reshape(-1, 3), axis=0).max())
        assert mine.volume == pytest.approx(theirs.volume, abs=1e-9 * size**3), path
        assert mine.centroid == pytest.approx(theirs.center_mass, abs=1e-9 * size), path
        assert mine.inertia == pytest.approx(theirs.inertia, abs=1e-9 * size**5), path
        compared += 1
    assert compared == 320


@pytest.mark.slow
def test_hulls_of_corpus_meshes_are_scipys(corpus_meshes):
    """The hull through coal against scipy's ConvexHull integrated by trimesh: volume,
    centroid, inertia, diagonal, and the distance outside it of points around the mesh,
    on every 4th mesh file of the corpus (every format)."""
    from scipy.spatial import ConvexHull
    from trimesh.triangles import mass_properties

    rng = np.random.default_rng(0)
    for path in sorted(corpus_meshes)[::4]:
        points = vertices(corpus_meshes[path][1])[0]
        found = solids.hull(points)
        reference = ConvexHull(points)
        assert found is not None, path
        fill, normals, offsets, diagonal = found
        triangles = points[reference.simplices]
        outward = np.einsum("ij,ij->i", np.cross(triangles[:, 1] - triangles[:, 0],
                                                 triangles[:, 2] - triangles[:, 0]),
                            reference.equations[:, :3]) < 0
        triangles[outward] = triangles[outward][:, ::-1]
        theirs = mass_properties(triangles)
        size = float(np.ptp(points, axis=0).max())
        assert fill.volume == pytest.approx(reference.volume, rel=1e-9), path
        assert fill.centroid == pytest.approx(theirs.center_mass, abs=1e-9 * size), path
        assert fill.inertia == pytest.approx(theirs.inertia, abs=1e-9 * size**5), path
        corners = points[reference.vertices]
        assert diagonal == pytest.approx(np.linalg.norm(np.ptp(corners, axis=0)), rel=1e-12)
        probes = points.mean(0) + size * rng.uniform(-1, 1, (50, 3))
        mine = (probes @ normals.T - offsets).max(axis=1)
        scipy_side = (probes @ reference.equations[:, :3].T + reference.equations[:, 3]).max(1)
        assert mine == pytest.approx(scipy_side, abs=1e-9 * size), path


def test_a_corner_with_more_neighbours_than_coal_keeps_falls_back_to_scipy():
    """A cone of 400 sections: its apex has 400 hull neighbours, more than coal's 255;
    the hull is scipy's then, with the cone's volume πr²h/3 (to the polygon's area)."""
    angles = np.arange(400) * 2 * math.pi / 400
    rim = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(400)])
    found = solids.hull(np.vstack([rim, [[0.0, 0.0, 2.0]]]))
    assert found is not None
    polygon = 400 / 2 * math.sin(2 * math.pi / 400)
    assert found[0].volume == pytest.approx(polygon * 2 / 3, rel=1e-12)
    assert found[0].centroid == pytest.approx([0, 0, 0.5], abs=1e-12)


@pytest.mark.parametrize("points", [
    np.zeros((0, 3)), np.eye(3), np.ones((10, 3)),
    np.outer(np.arange(10.0), [1.0, 2.0, 3.0]),
    np.column_stack([np.random.default_rng(1).uniform(size=(50, 2)), np.zeros(50)]),
    np.column_stack([np.random.default_rng(2).uniform(size=(50, 2)),
                     1e-13 * np.random.default_rng(3).uniform(size=50)]),
    np.full((5, 3), 1e300) * [[1, 1, 1]] * np.arange(1, 6)[:, None],
], ids=["empty", "three", "one-point", "line", "plane", "plane-1e-13", "huge-line"])
def test_points_that_span_no_volume_have_no_hull(points):
    """None, where Qhull would fail (and coal's, crash)."""
    assert solids.hull(points) is None


@settings(max_examples=150, deadline=None)
@given(st.integers(4, 60), st.sampled_from([0.0, 1e-14, 1e-10, 1e-6, 1e-3, 1.0]),
       st.sampled_from([1e-9, 1e-3, 1.0, 1e3, 1e9]), st.integers(0, 2**32 - 1))
def test_thin_and_scaled_point_sets_give_a_hull_or_none(count, thickness, scale, seed):
    """Planes with noise of any thickness, at any scale and place: either None or a hull
    with positive volume that holds every point (distance outside ≤ 1e-9 of the size)."""
    rng = np.random.default_rng(seed)
    flat = np.column_stack([rng.uniform(-1, 1, (count, 2)), thickness * rng.uniform(-1, 1, count)])
    rotation = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    points = (flat @ rotation.T + rng.uniform(-5, 5, 3)) * scale
    found = solids.hull(points)
    if found is not None:
        fill, normals, offsets, diagonal = found
        assert fill.volume > 0 and diagonal > 0
        assert (points @ normals.T - offsets).max() <= 1e-9 * scale * 10


def test_primitives_are_trimeshs():
    """box, the 64-sided cylinder and the level-3 icosphere: volume, inertia and extents
    equal to trimesh.creation's (the shapes robodyn used before its own)."""
    import trimesh

    pairs = [(solids.box((0.3, 0.2, 0.1)), trimesh.creation.box((0.3, 0.2, 0.1))),
             (solids.cylinder(0.05, 0.4), trimesh.creation.cylinder(radius=0.05, height=0.4,
                                                                     sections=64)),
             (solids.sphere(0.07), trimesh.creation.icosphere(subdivisions=3, radius=0.07))]
    for mine, theirs in pairs:
        fill = solids.fill(mine)
        assert closed(mine) and len(mine) == len(theirs.faces)
        assert fill.volume == pytest.approx(theirs.volume, rel=1e-12)
        assert fill.inertia == pytest.approx(theirs.moment_inertia, rel=1e-9, abs=1e-15)
        assert np.ptp(mine.reshape(-1, 3), axis=0) == pytest.approx(theirs.extents, rel=1e-12)


THIN_SETS = """
import numpy as np
from robodyn.checks import solids
rng = np.random.default_rng(7)
answers = []
def judged(points):
    found = solids.hull(points)
    return found is None or found[0].volume > 0
tetrahedron = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 1e-8]])
answers.append(solids.hull(tetrahedron)[0].volume == __import__("pytest").approx(1e-8 / 6))
for thinness in (2e-9, 5e-9, 1e-8, 2e-8, 4.4e-8, 1e-7, 1e-6, 1e-4, 9e-4, 2e-3):
    for count in (5, 40, 400):
        flat = np.column_stack([rng.uniform(-1, 1, (count, 2)),
                                thinness * rng.uniform(-1, 1, count)])
        rotation = np.linalg.qr(rng.standard_normal((3, 3)))[0]
        points = (flat @ rotation.T).astype(np.float32).astype(float) * 1000 * 0.001
        answers.append(judged(points))
plate = np.array([[x, y, 0.0] for x in np.linspace(0, 1, 40) for y in np.linspace(0, 1, 40)])
tilted = (plate @ np.linalg.qr(rng.standard_normal((3, 3)))[0].T).astype(np.float32)
answers.append(judged(tilted.astype(float)))
print(all(answers), len(answers))
"""


def test_thin_point_sets_never_reach_coals_qhull():
    """Sets thinner than 1e-3 of their size go to scipy's Qhull (coal's crashes the
    process on them: a tetrahedron 1e-8 high, float32 plates rotated off the axes,
    thinness up to 4.4e-8 did); run in a child, so a crash is a failure, not the end."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", THIN_SETS], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr[-500:]
    assert done.stdout.split() == ["True", "32"]


@pytest.mark.parametrize("scale", [1e-60, 1e70, 1e150, 1e300])
def test_hulls_of_absurd_sizes_have_no_volume_not_an_overflow(scale):
    """Coordinates whose hull moments (size⁵) leave float64: None, no OverflowError."""
    assert solids.hull(np.vstack([np.zeros(3), np.eye(3)]) * scale) is None
