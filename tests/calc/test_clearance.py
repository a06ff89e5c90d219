"""The collision check of excitation trajectories (calc/clearance.py): covering spheres
against points drawn inside boxes and cylinders, and a two-joint arm's heights above the
ground and gap to its base against their closed forms (values, derivatives, the first
contact), with the pairs and links left out as the module says."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.calc import clearance as module
from robodyn.calc.clearance import MAX_SPHERES_PER_SHAPE, Clearance, covering, sphere_count
from robodyn.description.load import load_description, parse_description
from robodyn.description.records import Geometry, Pose
from robodyn.model import build_model

INERTIAL = ('<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" '
            'ixy="0" ixz="0" iyz="0"/></inertial>')


def _sphere(xyz: str, radius: float) -> str:
    return (f'<collision><origin xyz="{xyz}"/><geometry><sphere radius="{radius}"/>'
            "</geometry></collision>")


def _arm(base_radius: float = 0.1, pivot: float = 1.0, extra: str = "") -> str:
    """A base sphere (radius `base_radius`) at the shoulder, `pivot` m above the ground;
    j1 tilts about y (range ±1, middle 0), link1 carries a 0.05 m sphere 0.5 m out; j2,
    1 m out, turns about link1's z (range ±3), link2 a 0.1 m sphere 1 m beyond it.

    With q = (q1, q2): link1's lowest point is at pivot − 0.05 − 0.5 sin q1, link2's at
    pivot − 0.1 − (1 + cos q2) sin q1, and link2's sphere is √(2 + 2 cos q2) m from the
    base sphere's centre (both rotations keep the shoulder fixed)."""
    return f"""<robot name="arm">
  <link name="base">{_sphere(f"0 0 {pivot}", base_radius)}</link>
  <link name="link1">{INERTIAL}{_sphere("0.5 0 0", 0.05)}</link>
  <link name="link2">{INERTIAL}{_sphere("1 0 0", 0.1)}</link>{extra}
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/>
    <origin xyz="0 0 {pivot}"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"""


def _clearance(text: str) -> Clearance:
    model = build_model(parse_description(text.encode(), "arm.urdf"))
    return Clearance(model, np.zeros(len(model.joints)))


def _closed_form(positions: np.ndarray, pivot: float = 1.0) -> np.ndarray:
    """(M, 3): link1's and link2's heights and link2's gap to the base [m]."""
    q1, q2 = positions.T
    return np.column_stack([pivot - 0.05 - 0.5 * np.sin(q1),
                            pivot - 0.1 - (1 + np.cos(q2)) * np.sin(q1),
                            np.sqrt(2 + 2 * np.cos(q2)) - 0.2])


@pytest.fixture(scope="module")
def arm() -> Clearance:
    return _clearance(_arm())


def _inside(points: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Whether each point lies in some sphere (to 1e-12 m)."""
    distance = np.linalg.norm(points[:, None, :] - centres[None], axis=2)
    return (distance <= radii[None] + 1e-12).any(axis=1)


@pytest.mark.parametrize("shape", [
    Geometry("collision", "box", (0.325, 0.08, 0.06), Pose()),
    Geometry("collision", "box", (0.1, 0.5, 0.2), Pose((0.1, -0.2, 0.3), (0.3, -0.7, 1.2))),
    Geometry("collision", "cylinder", (0.04, 0.392), Pose((0.0, 0.0, 0.2), (1.5708, 0, 0))),
    Geometry("collision", "cylinder", (0.2, 0.05), Pose()),
])
def test_covering_spheres_contain_the_shape(shape, rng):
    """Points drawn in a box or cylinder (corners and rims included), placed by the
    shape's origin, all lie inside the covering spheres; each sphere is at most √5/2 of
    the shape's half-width across its long axis (a chain, not one large sphere)."""
    centres, radii = covering(shape)
    if shape.shape == "box":
        half = np.asarray(shape.size) / 2
        local = rng.uniform(-half, half, (4000, 3))
        corners = np.array(np.meshgrid(*[[-h, h] for h in half])).reshape(3, -1).T
        local = np.vstack([local, corners])
        across = np.hypot(*np.delete(half * 2, np.argmax(half))) / 2
    else:
        radius, length = shape.size
        angle = rng.uniform(0, 2 * np.pi, 4000)
        reach = radius * np.sqrt(rng.uniform(0, 1, 4000))
        reach[:200] = radius  # the rim
        height = rng.uniform(-length / 2, length / 2, 4000)
        height[:100] = length / 2
        local = np.column_stack([reach * np.cos(angle), reach * np.sin(angle), height])
        across = radius
    points = local @ shape.origin.rotation().T + np.asarray(shape.origin.xyz)
    assert _inside(points, centres, radii).all()
    assert radii.max() <= np.sqrt(5) / 2 * across + 1e-12


def test_a_sphere_is_covered_by_itself():
    """A sphere's covering is the sphere, at its origin."""
    centres, radii = covering(Geometry("collision", "sphere", (0.07,), Pose((1.0, 2.0, 3.0))))
    np.testing.assert_array_equal(centres, [[1.0, 2.0, 3.0]])
    np.testing.assert_array_equal(radii, [0.07])


def test_checked_links_and_pairs(arm):
    """Every link with a sphere is a body; the moving links are checked against the
    ground (not the root); only link2–base is a pair (link1 touches both others through
    a joint)."""
    assert [b.link for b in arm.bodies] == ["base", "link1", "link2"]
    assert arm.grounded == [1, 2]
    assert arm.pairs == [(2, 0)]
    assert arm.checked and arm.skipped_meshes == []


def test_the_files_link_order_changes_nothing(arm):
    """The links written child first (link2, link1, base): the same pair and links are
    checked, whichever body of a pair comes first."""
    text = _arm()
    links = [text[text.index(f'  <link name="{name}">'):text.index("</link>",
             text.index(f'  <link name="{name}">')) + len("</link>\n")]
             for name in ("base", "link1", "link2")]
    reversed_text = text.replace("".join(links), "".join(links[::-1]))
    assert reversed_text != text
    backwards = _clearance(reversed_text)
    assert [b.link for b in backwards.bodies] == ["link2", "link1", "base"]
    assert backwards.pairs == [(2, 0)] and backwards.grounded == [0, 1]
    poses = np.array([[0.3, 1.0], [0.1, 2.9]])
    np.testing.assert_allclose(backwards.per_sample(poses)[:, [1, 0, 2]],
                               arm.per_sample(poses), atol=1e-12)


def test_clearances_are_the_closed_forms(arm):
    """Per sample, the heights and the gap are the closed forms; the call gives each
    one's least over the samples."""
    poses = np.array([[0.0, 0.0], [0.3, 1.0], [0.6, 0.0], [0.0, 2.9], [-0.8, -2.5]])
    expected = _closed_form(poses)
    np.testing.assert_allclose(arm.per_sample(poses), expected, atol=1e-12)
    np.testing.assert_allclose(arm(poses), expected.min(axis=0), atol=1e-12)


def test_gradient_is_the_closed_forms_derivative(arm):
    """Each clearance's sample is where it is least, and its derivative there is the
    closed form's: ∂h1/∂q1 = −0.5 cos q1, ∂h2/∂q = (−(1 + cos q2) cos q1, sin q2 sin q1),
    ∂gap/∂q = (0, −sin q2 / √(2 + 2 cos q2))."""
    poses = np.array([[0.0, 0.0], [0.3, 1.0], [0.6, 0.4], [0.1, 2.9]])
    values, where, derivative = arm.gradient(poses)
    expected = _closed_form(poses)
    np.testing.assert_array_equal(where, expected.argmin(axis=0))
    np.testing.assert_allclose(values, expected.min(axis=0), atol=1e-12)
    (q1, _), (r1, r2), (_, s2) = poses[where]
    np.testing.assert_allclose(derivative, [
        [-0.5 * np.cos(q1), 0.0],
        [-(1 + np.cos(r2)) * np.cos(r1), np.sin(r2) * np.sin(r1)],
        [0.0, -np.sin(s2) / np.sqrt(2 + 2 * np.cos(s2))]], atol=1e-6)


def test_first_contact_names_the_links_and_the_time(arm):
    """q2 ramping to 3 rad brings link2 onto the base once √(2 + 2 cos q2) < 0.2; tilting
    q1 to 1 rad puts link2 on the ground once 0.9 < 2 sin q1; a clear run is None."""
    t = np.linspace(0.0, 3.0, 301)
    ramp = np.column_stack([np.zeros_like(t), t])
    hit = int(np.flatnonzero(np.sqrt(2 + 2 * np.cos(t)) < 0.2)[0])
    assert arm.first_contact(t, ramp) == f"link2 and base at t = {t[hit]:.4g} s"
    tilt = np.column_stack([t / 3, np.zeros_like(t)])
    down = int(np.flatnonzero(2 * np.sin(t / 3) > 0.9)[0])
    assert arm.first_contact(t, tilt) == f"link2 and the ground at t = {t[down]:.4g} s"
    assert arm.first_contact(t, np.zeros_like(ramp)) is None


def test_what_touches_at_the_reference_is_not_checked():
    """A base sphere reaching past link2 at the middle of the ranges (radius 2.5 m) drops
    that pair; a shoulder 0.04 m up puts both links' spheres partly below the ground at
    the reference, so neither is checked against it (the pair still is)."""
    big = _clearance(_arm(base_radius=2.5))
    assert big.pairs == [] and big.grounded == [1, 2]
    low = _clearance(_arm(pivot=0.04))
    assert low.grounded == [] and low.pairs == [(2, 0)]
    poses = np.array([[0.2, 2.0]])
    np.testing.assert_allclose(low.per_sample(poses), _closed_form(poses, 0.04)[:, 2:],
                               atol=1e-12)


def test_meshes_are_skipped_and_said():
    """A link whose collision is a mesh is listed as skipped and is no body; with a
    sphere beside the mesh it is a body too."""
    mesh = ('<collision><geometry><mesh filename="part.stl"/></geometry></collision>')
    extra = (f'<link name="shell">{INERTIAL}{mesh}</link>'
             f'<link name="both">{INERTIAL}{mesh}{_sphere("0 0 0", 0.01)}</link>'
             '<joint name="s" type="fixed"><parent link="link2"/><child link="shell"/></joint>'
             '<joint name="b" type="fixed"><parent link="link1"/><child link="both"/></joint>')
    clearance = _clearance(_arm(extra=extra))
    assert clearance.skipped_meshes == ["shell", "both"]
    assert [b.link for b in clearance.bodies] == ["base", "link1", "link2", "both"]


def test_a_robot_without_shapes_checks_nothing():
    """No collision primitives: no bodies, nothing checked, (M, 0) clearances, no
    contact."""
    bare = _arm().replace("<collision>", "<visual>").replace("</collision>", "</visual>")
    clearance = _clearance(bare)
    assert clearance.bodies == [] and not clearance.checked
    poses = np.zeros((3, 2))
    assert clearance.per_sample(poses).shape == (3, 0)
    assert clearance.first_contact(np.arange(3.0), poses) is None


def test_the_pendulum_checks_nothing():
    """The pendulum's bob hangs 0.55 m below the ground plane at the reference, and bob
    and base are joined by the pivot: nothing left to check."""
    model = build_model(load_description("pendulum"))
    clearance = Clearance(model, np.zeros(1))
    assert [b.link for b in clearance.bodies] == ["base", "bob"]
    assert not clearance.checked


def test_pair_gaps_are_the_least_over_every_sphere_pair(rng):
    """Each pair's gap is the least, over the two links' covering spheres, of the world
    distance between centres minus both radii (Pinocchio's frame placements, sphere by
    sphere); ir6 over random poses, twice (the second reuses the pairs' spheres)."""
    import pinocchio as pin

    import robodyn

    model = robodyn.load("ir6").model
    clearance = Clearance(model, np.zeros(len(model.joints)))
    positions = rng.uniform(-1.5, 1.5, (7, len(model.joints)))
    data = model.model.createData()
    expected = np.full((len(positions), len(clearance.pairs)), np.inf)
    for m, q in enumerate(positions):
        pin.framesForwardKinematics(model.model, data, model.configuration(q))
        world = [b.centres @ data.oMf[b.frame].rotation.T + data.oMf[b.frame].translation
                 for b in clearance.bodies]
        for index, (i, k) in enumerate(clearance.pairs):
            for a, ra in zip(world[i], clearance.bodies[i].radii, strict=True):
                for b, rb in zip(world[k], clearance.bodies[k].radii, strict=True):
                    expected[m, index] = min(expected[m, index],
                                             np.linalg.norm(a - b) - ra - rb)
    assert clearance.pairs
    for _ in range(2):
        gaps = clearance.per_sample(positions)[:, len(clearance.grounded):]
        np.testing.assert_allclose(gaps, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("size, shape", [((1.0, 0.0, 0.0), "box"), ((0.0, 0.0, 2.0), "box"),
                                         ((1.0, 1e-9, 1e-9), "box"), ((1e-12, 1000.0), "cylinder"),
                                         ((0.01, 1.0), "cylinder")])
def test_a_shape_far_longer_than_wide_gets_at_most_the_cap_of_spheres(size, shape, rng):
    """A box of zero or 1e-9 m thickness, or a cylinder 1e15 times longer than wide, was
    covered by a sphere per width (10⁹ of them: 24 GB, then the kernel killed excite): it
    gets at most MAX_SPHERES_PER_SHAPE larger spheres, counted before any is made, that
    still contain every point of it."""
    geometry = Geometry("collision", shape, size, Pose((0.1, 0.0, 0.2), (0.3, 0.2, 0.1)))
    centres, radii = covering(geometry)
    assert len(radii) == sphere_count(geometry) <= MAX_SPHERES_PER_SHAPE
    if shape == "box":
        half = np.asarray(size) / 2
        local = rng.uniform(-half, half, (2000, 3))
    else:
        radius, length = size
        angle = rng.uniform(0, 2 * np.pi, 2000)
        local = np.column_stack([radius * np.cos(angle), radius * np.sin(angle),
                                 rng.uniform(-length / 2, length / 2, 2000)])
    points = local @ geometry.origin.rotation().T + np.asarray(geometry.origin.xyz)
    scale = max(size)
    distance = np.linalg.norm(points[:, None, :] - centres[None], axis=2)
    assert (distance <= radii[None] + 1e-12 * scale).any(axis=1).all()


def test_too_many_spheres_check_nothing_and_say_so(monkeypatch):
    """A robot whose primitives would take more covering spheres than MAX_SPHERES (here
    lowered to 2; the arm's three take 3) makes none and checks nothing; excite's summary
    says why instead of claiming there are no primitives."""
    from robodyn.calc.excite import _collision_words

    monkeypatch.setattr(module, "MAX_SPHERES", 2)
    clearance = _clearance(_arm())
    assert clearance.too_many == 3 and clearance.bodies == [] and not clearance.checked
    assert clearance.per_sample(np.zeros((4, 2))).shape == (4, 0)
    assert _collision_words(clearance, None) == (
        "not checked: the collision primitives take 3 covering spheres, more than 2048")


def test_samples_are_judged_in_bounded_chunks_with_the_same_answers(monkeypatch, rng):
    """ir6 over 50 poses (10 at the reference, then random) with CHUNK lowered so that 3
    samples are judged at a time (and at most that many reach `_gaps`): the clearances,
    the per-sample values, the gradient and the first contact are those of one chunk,
    exactly; a contact in a later
    chunk is timed from its own sample."""
    import robodyn

    model = robodyn.load("ir6").model
    clearance = Clearance(model, np.zeros(len(model.joints)))
    positions = rng.uniform(-2.5, 2.5, (50, len(model.joints)))
    positions[:10] = 0.0  # the reference: clear, so the first contact is in a later chunk
    t = np.arange(50) * 0.1
    whole = (clearance(positions), clearance.per_sample(positions),
             clearance.gradient(positions), clearance.first_contact(t, positions))
    widest = max(len(clearance._radii), len(clearance._sphere_pairs(clearance.pairs)[0]))
    monkeypatch.setattr(module, "CHUNK", 3 * widest)
    seen = []
    gaps = clearance._gaps
    monkeypatch.setattr(clearance, "_gaps", lambda p, pairs: seen.append(len(p)) or gaps(p, pairs))
    chunked = (clearance(positions), clearance.per_sample(positions),
               clearance.gradient(positions), clearance.first_contact(t, positions))
    assert max(seen) == 3
    np.testing.assert_array_equal(chunked[0], whole[0])
    np.testing.assert_array_equal(chunked[1], whole[1])
    for a, b in zip(chunked[2], whole[2], strict=True):
        np.testing.assert_array_equal(a, b)
    assert chunked[3] == whole[3] and whole[3] is not None
    late = np.flatnonzero((whole[1] < 0).any(axis=1))[0]
    assert late >= 10 and whole[3].endswith(f"at t = {t[late]:.4g} s")


def test_links_on_fixed_joints_are_placed_through_their_joint(rng):
    """Links carried by fixed joints (spheres at offsets, origins rotated) are placed
    through the moving joint that carries them: every checked height and gap equals the
    one from Pinocchio's own frame placements (oMf), sphere by sphere, over random poses."""
    import pinocchio as pin

    extra = "".join(
        f'<link name="f{i}">{_sphere(f"0.1 {0.05 * i} 0.02", 0.03)}</link>'
        f'<joint name="fj{i}" type="fixed"><parent link="{("link1", "link2")[i % 2]}"/>'
        f'<child link="f{i}"/><origin xyz="0.3 0 {0.1 * i}" rpy="0.3 {0.2 * i} 0.1"/></joint>'
        for i in range(4))
    clearance = _clearance(_arm(extra=extra))
    model = clearance.model
    positions = rng.uniform(-1.0, 1.0, (9, 2))
    data = model.model.createData()
    expected = []
    for q in positions:
        pin.framesForwardKinematics(model.model, data, model.configuration(q))
        world = [b.centres @ data.oMf[b.frame].rotation.T + data.oMf[b.frame].translation
                 for b in clearance.bodies]
        heights = [float((w[:, 2] - b.radii).min()) for w, b in zip(world, clearance.bodies,
                                                                     strict=True)]
        gaps = [min(np.linalg.norm(a - c) - ra - rc
                    for a, ra in zip(world[i], clearance.bodies[i].radii, strict=True)
                    for c, rc in zip(world[k], clearance.bodies[k].radii, strict=True))
                for i, k in clearance.pairs]
        expected.append([heights[i] for i in clearance.grounded] + gaps)
    assert len(clearance.bodies) == 7 and clearance.pairs and clearance.grounded
    np.testing.assert_allclose(clearance.per_sample(positions), expected, rtol=0, atol=1e-12)
