"""Self-intersection of triangle surfaces: single triangle pairs whose crossing (or mere
touching) is seen by construction, a shallow poke judged against the mesh's size at any
scale, and on rotated boxes every pair named is one plain linear algebra also finds
crossing, whatever the chunking and grid."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.checks.solids import box
from robodyn.description.meshes import intersection
from robodyn.description.meshes.intersection import self_intersection

from support import piercing_point

#: a triangle in the plane z = 0 holding (0, -0.5, 0) well inside it
FLOOR = np.array([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]])
#: a triangle in the plane x = 0 whose vertical edge passes through FLOOR at (0, -0.5, 0)
WALL = np.array([[0.0, -0.5, -1.0], [0.0, -0.5, 1.0], [0.0, 2.0, 0.0]])


def _pierces(edges: np.ndarray, triangle: np.ndarray) -> bool:
    """Whether an edge of one triangle passes through the inside of the other (its
    barycentric coordinates all above 1e-9: `support.piercing_point`)."""
    return piercing_point(edges, triangle, 1e-9) is not None


def _crossing(a: np.ndarray, b: np.ndarray) -> bool:
    return _pierces(a, b) or _pierces(b, a)


def _rotation(rng: np.random.Generator) -> np.ndarray:
    """A random proper rotation (QR of a Gaussian matrix, signs fixed)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def test_fewer_than_two_triangles_cannot_cross():
    """No triangle, or one, has no pair: None."""
    assert self_intersection(np.zeros((0, 3, 3))) is None
    assert self_intersection(FLOOR[None]) is None


def test_two_crossing_triangles_are_named_among_others():
    """WALL through FLOOR is found, as their indices (sorted) among far-away triangles."""
    far = FLOOR + np.array([0.0, 0.0, 50.0])
    assert self_intersection(np.array([FLOOR, WALL])) == (0, 1)
    assert self_intersection(np.array([far, WALL, far + 10.0, FLOOR])) == (1, 3)


def test_touching_is_not_crossing():
    """A corner resting on the other's plane, an edge on it, two coplanar overlapping
    triangles, and a fold along a shared edge: no pair crosses."""
    corner = np.array([[0.0, -0.5, 0.0], [0.0, -0.5, 1.0], [0.0, 0.5, 1.0]])
    edge = np.array([[0.0, -0.8, 0.0], [0.0, 0.2, 0.0], [0.0, -0.3, 1.0]])
    flat = FLOOR * 0.5 + [0.2, 0.1, 0.0]
    fold = np.array([FLOOR[0], FLOOR[1], [0.0, 0.5, -0.7]])  # shares FLOOR's edge 0–1
    for other in (corner, edge, flat, fold):
        assert self_intersection(np.array([FLOOR, other])) is None


def test_a_shared_corner_hides_no_crossing():
    """A triangle sharing FLOOR's corner (0, 1, 0) whose opposite edge still pierces it
    crosses it (only shared edges make neighbours)."""
    through = np.array([FLOOR[2], [0.0, -0.5, -1.0], [0.0, -0.5, 1.0]])
    assert _crossing(FLOOR, through)
    assert self_intersection(np.array([FLOOR, through])) == (0, 1)


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
def test_a_poke_shallower_than_the_touch_share_is_a_touch(scale):
    """A wall dipping 1e-5 of the mesh's size below FLOOR touches it; 1e-2 crosses it; at
    any scale (the tolerance is a share of the mesh's size)."""
    def dipping(depth: float) -> np.ndarray:
        wall = np.array([[0.0, -0.5, -depth], [0.3, -0.5, 1.0], [-0.3, -0.5, 1.0]])
        return np.array([FLOOR, wall]) * scale

    size = np.sqrt(2**2 + 2**2 + 1)  # the two triangles' box diagonal, at depth 0
    assert self_intersection(dipping(1e-5 * size)) is None
    assert self_intersection(dipping(1e-2 * size)) == (0, 1)


@pytest.fixture(scope="module")
def crossed_boxes() -> np.ndarray:
    """Two unit boxes, each turned by a random rotation, the second shifted by 0.6 m:
    they pass through each other (24 triangles)."""
    rng = np.random.default_rng(7)
    one, two = (box((1.0, 1.0, 1.0)) @ _rotation(rng).T for _ in range(2))
    return np.concatenate([one, two + np.array([0.6, 0.1, -0.2])])


def test_the_pair_named_crosses_by_plain_linear_algebra(crossed_boxes):
    """On the rotated boxes the pair found is one that plain linear algebra finds
    crossing, and no pair within one box is (a closed box does not cross itself)."""
    pairs = {(a, b) for a in range(24) for b in range(a + 1, 24)
             if _crossing(crossed_boxes[a], crossed_boxes[b])}
    assert pairs and all(a < 12 <= b for a, b in pairs)
    assert self_intersection(crossed_boxes) in pairs
    assert self_intersection(crossed_boxes[:12]) is None
    assert self_intersection(crossed_boxes[12:]) is None


def test_order_and_chunking_do_not_change_the_verdict(crossed_boxes, monkeypatch):
    """Triangles shuffled, and candidate pairs tested 5 at a time: the pair named is
    still one that crosses (mapped back through the shuffle)."""
    order = np.random.default_rng(11).permutation(24)
    monkeypatch.setattr(intersection, "PAIR_CHUNK", 5)
    found = self_intersection(crossed_boxes[order])
    assert found is not None and found[0] < found[1]
    assert _crossing(crossed_boxes[order[found[0]]], crossed_boxes[order[found[1]]])


@pytest.mark.parametrize("entries", [4, intersection.ENTRIES_PER_TRIANGLE, 10**6])
def test_one_large_triangle_through_a_fine_patch(monkeypatch, entries):
    """A 20×20 patch of 5 cm squares in z = 0 and one 20 m triangle standing through its
    middle (the grid's cells grow for it): found, the big triangle and a patch triangle
    its plane x = 0.525 cuts, whatever the cells' budget; the patch alone is clean."""
    monkeypatch.setattr(intersection, "ENTRIES_PER_TRIANGLE", entries)
    squares = [np.array([a, b, 0.0]) * 0.05 for a in range(20) for b in range(20)]
    dx, dy = np.array([0.05, 0.0, 0.0]), np.array([0.0, 0.05, 0.0])
    patch = np.array([t for p in squares for t in ([p, p + dx, p + dx + dy],
                                                   [p, p + dx + dy, p + dy])])
    big = np.array([[0.525, -10.0, -10.0], [0.525, 10.0, -10.0], [0.525, 0.5, 10.0]])
    found = self_intersection(np.concatenate([patch, big[None]]))
    assert found is not None and found[1] == len(patch)
    assert patch[found[0]][:, 0].min() == pytest.approx(0.5)  # the column x ∈ [0.5, 0.55]
    assert self_intersection(patch) is None


def _brute_force(triangles: np.ndarray) -> tuple[int, int] | None:
    """The first crossing pair (i, j), i < j, in lexicographic order, testing every pair
    of triangles whose boxes overlap with the module's own pair test: no grid."""
    points, faces = intersection.vertices(np.asarray(triangles, dtype=float))
    mesh = intersection._Mesh(points[faces], faces)
    i, j = np.triu_indices(len(triangles), 1)
    keep = np.all((mesh.low[j] <= mesh.high[i]) & (mesh.low[i] <= mesh.high[j]), axis=1)
    found = [pair for k in range(0, int(keep.sum()), 10_000)
             if (pair := mesh.first_crossing(i[keep][k:k + 10_000], j[keep][k:k + 10_000]))]
    return min(found, default=None)


def _random_cases(seed: int) -> list[np.ndarray]:
    """Two icospheres pushed into each other, a box through a rotated box, a wavy sheet
    folded back through itself, and a soup of triangles of sizes over three decades
    (needles among them), all at a random scale and offset."""
    from robodyn.checks.solids import sphere

    rng = np.random.default_rng(seed)
    scale, offset = 10.0 ** rng.uniform(-3, 2), rng.normal(size=3) * 5
    one = sphere(1.0, 2) @ _rotation(rng).T
    two = sphere(rng.uniform(0.3, 1.5), 2) @ _rotation(rng).T + rng.normal(size=3) * 0.6
    boxes = np.concatenate([box((1.0, 1.0, 1.0)),
                            box((0.5, 2.0, 0.7)) @ _rotation(rng).T + rng.normal(size=3) * 0.4])
    n = 12
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    z = 0.05 * np.sin(6 * x + rng.uniform(0, 6)) * np.cos(5 * y)
    grid = np.stack([x, y, z], axis=-1)
    quads = [(grid[a, b], grid[a + 1, b], grid[a + 1, b + 1], grid[a, b + 1])
             for a in range(n - 1) for b in range(n - 1)]
    sheet = np.array([t for p, q, r, s in quads for t in ((p, q, r), (p, r, s))])
    tilt = rng.uniform(0.05, 0.3)  # the sheet folded back over itself, dipping through it
    folded = sheet * np.array([-1.0, 1.0, 1.0]) + np.array([1.0, 0.0, 0.0])
    folded[..., 2] = -folded[..., 2] + tilt * (folded[..., 0] - 0.5)
    fold = np.concatenate([sheet, folded[:, ::-1]])
    sizes = 10.0 ** rng.uniform(-3, 0, (300, 1, 1))
    soup = rng.uniform(-1, 1, (300, 1, 3)) + rng.normal(size=(300, 3, 3)) * sizes
    soup[:20] = soup[:20, [0]] + np.linspace(0, 1, 3)[:, None] * rng.normal(size=(20, 1, 3))
    return [c * scale + offset for c in (np.concatenate([one, two]), boxes, fold, soup)]


@pytest.mark.parametrize("chunk", [37, intersection.PAIR_CHUNK])
@pytest.mark.parametrize("entries", [2, intersection.ENTRIES_PER_TRIANGLE])
def test_the_pair_named_is_the_first_of_all_pairs(monkeypatch, chunk, entries):
    """On random meshes (shells through each other, a fold, a soup of needles and flakes)
    the pair named is the one testing every pair of overlapping boxes names, whatever the
    chunk of pairs and the grid's budget; each kind crosses on some seeds."""
    monkeypatch.setattr(intersection, "PAIR_CHUNK", chunk)
    monkeypatch.setattr(intersection, "ENTRIES_PER_TRIANGLE", entries)
    crossed = [0, 0, 0, 0]
    for seed in range(12):
        for kind, triangles in enumerate(_random_cases(seed)):
            expected = _brute_force(triangles)
            assert self_intersection(triangles) == expected, (seed, kind)
            crossed[kind] += expected is not None
    assert all(c > 0 for c in crossed), crossed
