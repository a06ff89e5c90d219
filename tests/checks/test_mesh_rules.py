"""The mesh geometry rules on box bodies whose mass properties are closed forms: the
metrics of a consistent link, and each rule (G004, G001, G005, G007, G006, G002, G003)
triggered by the one defect it describes, alone, with its threshold where it has one."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.checks import mesh_rules as R
from robodyn.checks.context import Target
from robodyn.checks.mesh_body import MeshBody, mesh_body
from robodyn.checks.options import CheckOptions
from robodyn.description.load import parse_description
from robodyn.description.records import Geometry, Pose

HAND = (0.08, 0.06, 0.04)  # [m], 0.5 kg: 2604 kg/m³
BAR = (0.3, 0.1, 0.05)  # [m], 2 kg: three distinct moments, anisotropy 8


def _box_inertia(mass: float, size) -> np.ndarray:  # type: ignore[no-untyped-def]
    a, b, c = size
    return mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def _body(size, xyz=(0.0, 0.0, 0.0)) -> MeshBody:  # type: ignore[no-untyped-def]
    body = mesh_body([Geometry("collision", "box", tuple(size), Pose(tuple(xyz)))], None)
    assert body is not None
    return body


def _target(**masses: float) -> Target:
    """A robot of one link per keyword, each with that mass (the first on line 2), welded
    to the hand."""
    links = "\n".join(f'<link name="{name}"><inertial><mass value="{mass}"/><inertia ixx="1" '
                      'ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>'
                      for name, mass in masses.items())
    joints = "".join(f'<joint name="to_{name}" type="fixed"><parent link="hand"/><child '
                     f'link="{name}"/></joint>' for name in masses if name != "hand")
    text = f'<robot name="r">\n{links}\n{joints}</robot>'
    description = parse_description(text.encode(), "r.urdf")
    return Target("r.urdf", description, None, CheckOptions())


def _judge(given: np.ndarray, com=(0.0, 0.0, 0.0), size=HAND, mass: float = 0.5,
           body: MeshBody | None = None, others=None) -> list:  # type: ignore[no-untyped-def]
    """The findings for a link 'hand' of `mass` whose body is the box `size` (or `body`)."""
    body = body or _body(size)
    target = _target(hand=mass, **{name: m for name, (_, m) in (others or {}).items()})
    link = target.description.link("hand")
    bodies = {"hand": (body, given, np.asarray(com, dtype=float))}
    bodies.update({name: (other, np.eye(3), np.zeros(3))
                   for name, (other, _) in (others or {}).items()})
    return list(R.judge(target, link, body, given, np.asarray(com, dtype=float), bodies))


def test_distance_is_relative_to_the_larger_tensor():
    """‖a − b‖ / max(‖a‖, ‖b‖): 0.5 between I and 2I, √2 between orthogonal unit tensors,
    symmetric, and 0 for two zero tensors."""
    one, x, y = np.eye(3), np.diag([1.0, 0, 0]), np.diag([0, 1.0, 0])
    assert R.distance(one, 2 * one) == pytest.approx(0.5) == R.distance(2 * one, one)
    assert R.distance(x, y) == pytest.approx(np.sqrt(2))
    assert R.distance(one, one) == 0.0 and R.distance(np.zeros((3, 3)), np.zeros((3, 3))) == 0


@pytest.mark.parametrize("name, order", sorted(R._SWAPS.items()))
def test_the_best_swap_undoes_an_axis_permutation(name, order):
    """A tensor whose axes were permuted is brought back by that permutation, with fit 0."""
    own = _box_inertia(2.0, BAR) + np.array([[0, 1e-4, 0], [1e-4, 0, 0], [0, 0, 0]])
    inverse = np.argsort(order)
    given = own[np.ix_(inverse, inverse)]
    assert R._best_swap(given, own) == (pytest.approx(0.0, abs=1e-12), name)


def test_a_links_own_box_gives_neutral_metrics():
    """The hand's tensor and centre are its box's: distances 0, trace ratios 1, size
    ratio 1 (the equivalent box is the box), density m / V, the centre 0.02 m inside;
    the long axis (x) over the broad one (z) is Ixx / Izz."""
    body, mass = _body(HAND), 0.5
    own = _box_inertia(mass, HAND)
    found = R.metrics(body, mass, own, np.zeros(3))
    assert found["distance"] == pytest.approx(0, abs=1e-9)
    assert found["origin_fit"] == pytest.approx(0, abs=1e-9)
    assert found["origin_shift"] == pytest.approx(0, abs=1e-9)
    assert found["trace_ratio"] == pytest.approx(1)
    assert found["hull_trace_ratio"] == pytest.approx(1)
    assert found["solid"] and found["size_ratio"] == pytest.approx(1)
    assert found["density"] == pytest.approx(mass / np.prod(HAND))
    assert found["outside"] == pytest.approx(-0.02)
    assert found["diagonal"] == pytest.approx(np.linalg.norm(HAND))
    assert found["outside_rel"] == pytest.approx(-0.02 / np.linalg.norm(HAND))
    assert found["anisotropy"] == pytest.approx(own[2, 2] / own[0, 0])
    assert found["axes_ratio"] == pytest.approx(own[0, 0] / own[2, 2])
    np.testing.assert_allclose(np.reshape(found["mesh"], (3, 3)), own, atol=1e-15)
    assert _judge(own) == []


def test_a_mesh_in_millimetres_without_scale_is_g004():
    """The hand's box drawn in mm and read as m: 1000× the body its inertia describes,
    filled at 2.6e-06 kg/m³, whose 1e9-fold is a real density."""
    (finding,) = _judge(_box_inertia(0.5, HAND), size=tuple(1000 * s for s in HAND))
    assert (finding.rule, finding.subject) == ("G004", "hand")
    assert "spans 80 × 60 × 40 m, 1e+03× the body its inertia describes" in finding.message
    assert "reads as millimetres with no scale" in finding.message
    assert finding.hint == 'add scale="0.001 0.001 0.001" to its <mesh>'
    assert finding.line == 2  # the hand's <inertial>


def test_a_mesh_scaled_down_twice_is_g004():
    """The hand's box 1000× too small: 1/1e+03 of its body, 2.6e+12 kg/m³."""
    (finding,) = _judge(_box_inertia(0.5, HAND), size=tuple(s / 1000 for s in HAND))
    assert finding.rule == "G004" and "1/1e+03 of the body" in finding.message
    assert "scaled down 1000× twice" in finding.message


def test_a_centre_of_mass_past_the_margin_is_g001():
    """Past the face at x = 0.04 by more than half the 0.1077 m diagonal: G001 with the
    distance; just within that margin: nothing."""
    margin = 0.5 * np.linalg.norm(HAND)
    own = _box_inertia(0.5, HAND)
    assert _judge(own, com=(0.04 + margin - 1e-4, 0, 0)) == []
    (finding,) = _judge(own, com=(0.04 + margin + 1e-3, 0, 0))
    assert finding.rule == "G001"
    assert f"lies {margin + 1e-3:.3g} m outside the convex hull" in finding.message
    assert "(the mesh's centroid is at 0, 0, 0 m)" in finding.message


def test_a_mass_that_overfills_its_mesh_is_g005():
    """100 kg in the hand's 1.92e-4 m³: 5.21e+05 kg/m³, above 30000."""
    (finding,) = _judge(_box_inertia(100.0, HAND), mass=100.0)
    assert finding.rule == "G005"
    assert f"is {100 / np.prod(HAND):.3g} kg/m³, outside 10–30000 kg/m³" in finding.message


def test_the_tensor_of_another_links_mesh_is_g007():
    """The hand given the 2 kg bar's tensor: it fits the bar's mesh at the bar's mass,
    not its own, and the message names the bar."""
    (finding,) = _judge(_box_inertia(2.0, BAR), others={"bar": (_body(BAR), 2.0)})
    assert finding.rule == "G007"
    assert "is that of link 'bar''s collision mesh at 2 kg" in finding.message
    assert "(copied from 'bar'?)" in finding.hint


def test_the_tensor_about_the_link_origin_is_g006():
    """The hand's box centred at x = 0.1 m and its tensor given about the link origin,
    I + m(|c|²1 − c cᵀ): G006 (not G002, whose trace ratio is 11 here)."""
    c, mass = np.array([0.1, 0.0, 0.0]), 0.5
    about_origin = _box_inertia(mass, HAND) + mass * (c @ c * np.eye(3) - np.outer(c, c))
    (finding,) = _judge(about_origin, com=c, body=_body(HAND, xyz=c))
    assert finding.rule == "G006" and "about the link frame's origin" in finding.message


def test_a_tensor_far_from_its_meshs_is_g002_beyond_the_trace_ratio():
    """100× the box's tensor: G002 giving the ratio; 29× (within 30) is let pass."""
    own = _box_inertia(0.5, HAND)
    (finding,) = _judge(100 * own)
    assert finding.rule == "G002" and "is 100× that of its collision mesh" in finding.message
    assert _judge(29 * own) == []


def test_a_tensor_with_exchanged_axes_is_g003():
    """The bar's tensor with x and z exchanged fits that swap exactly: G003 naming it."""
    own = _box_inertia(2.0, BAR)
    swapped = own[np.ix_((2, 1, 0), (2, 1, 0))]
    (finding,) = _judge(swapped, size=BAR, mass=2.0)
    assert finding.rule == "G003" and "with axes x and z exchanged" in finding.message


def test_a_tensor_stiff_about_the_long_axis_is_g003():
    """The bar (anisotropy 8) given a tensor no swap fits (best fit above 0.1) but that
    is 3.56× larger about the long axis x than about the broad axis z: G003."""
    given = np.diag([0.016, 0.0154, 0.0045])
    own = _box_inertia(2.0, BAR)
    found = R.metrics(_body(BAR), 2.0, given, np.zeros(3))
    assert found["swap_fit"] > R.FIT and found["anisotropy"] == pytest.approx(8.0)
    (finding,) = _judge(given, size=BAR, mass=2.0)
    assert finding.rule == "G003"
    assert f"its inertia is {0.016 / 0.0045:.3g}× its inertia about the mesh's broad axis" \
        in finding.message
    assert own[0, 0] < own[2, 2]  # x the long axis (least inertia), z the broad one


def test_tensor_text_blanks_rounding_noise():
    """_tensor writes six entries to 4 digits; entries under 1e-9 of the largest are 0."""
    matrix = np.array([[2e-3, 1e-15, 0], [1e-15, 3e-3, -4e-4], [0, -4e-4, 5e-3]])
    assert R._tensor(matrix) == ("ixx=0.002 iyy=0.003 izz=0.005 ixy=0 ixz=0 iyz=-0.0004 "
                                 "kg·m²")
