"""`correct`, one finding's sure correction or refusal, called directly (tests/checks/
test_fix.py runs the whole fix): the scalings of U002/U003, G002's tensor against the
closed form of a filled cylinder, I002/I003's nearest tensor against its moments, and
every refusal's reason."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robodyn.checks import corrections as C
from robodyn.checks.context import Target
from robodyn.checks.geometry import Filled
from robodyn.checks.options import CheckOptions
from robodyn.description.load import parse_description


def _target(inertial: str, shapes: str = "", **options) -> Target:
    """A robot whose one moving link 'l' has this <inertial> body and these shapes."""
    text = (f'<robot name="r"><link name="base"/><link name="l"><inertial>{inertial}'
            f'</inertial>{shapes}</link><joint name="j" type="revolute"><parent link="base"/>'
            '<child link="l"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" '
            'velocity="1"/></joint></robot>')
    description = parse_description(text.encode(), "r.urdf")
    return Target("r.urdf", description, None, CheckOptions(**options))


def _inertia(ixx: float, iyy: float, izz: float, ixy: float = 0.0) -> str:
    ixx, iyy, izz, ixy = (float(v) for v in (ixx, iyy, izz, ixy))
    return f'<inertia ixx="{ixx!r}" ixy="{ixy!r}" ixz="0" iyy="{iyy!r}" iyz="0" izz="{izz!r}"/>'


def _values(correction: C.Correction | C.Refusal) -> np.ndarray:
    """The corrected tensor, from a correction's six Computed entries."""
    assert isinstance(correction, C.Correction), correction
    v = {name: value.value for (_, name), value in correction.values.items()
         if isinstance(value, C.Computed)}
    return np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]],
                     [v["ixz"], v["iyz"], v["izz"]]])


#: the ir6 forearm: 2.3 kg, a cylinder's tensor (check reads it as a real link)
FOREARM = (2.3, 0.0303723, 0.0303723, 0.00184)


def test_a_finding_about_no_link_with_an_inertial_is_refused():
    """No subject, or a link without <inertial>: a refusal saying so."""
    target = _target(f'<mass value="1"/>{_inertia(1e-3, 1e-3, 1e-3)}')
    for subject in (None, "base"):
        refusal = C.correct(target, target.finding("U003", subject, "m"))
        assert isinstance(refusal, C.Refusal)
        assert refusal.reason == "the finding names no link with an <inertial>"


def test_an_inertia_in_kg_mm2_is_divided_by_a_million():
    """U003: each of the six entries scaled by 10⁻⁶ (exact decimal), the mass left."""
    target = _target(f'<mass value="2.3"/>{_inertia(30372.3, 30372.3, 1840.0)}')
    finding = target.finding("U003", "l", "m")
    correction = C.correct(target, finding)
    assert isinstance(correction, C.Correction) and correction.finding is finding
    assert correction.values == {("inertia", n): C.Scaled(-6) for n in C.INERTIA}
    assert "kg·mm²" in correction.summary


def test_a_mass_in_grams_is_divided_by_a_thousand():
    """U002 on the forearm at 2300 "kg": the mass alone is scaled by 10⁻³."""
    mass, ixx, iyy, izz = FOREARM
    target = _target(f'<mass value="{mass * 1000:g}"/>{_inertia(ixx, iyy, izz)}')
    correction = C.correct(target, target.finding("U002", "l", "m"))
    assert isinstance(correction, C.Correction)
    assert correction.values == {("mass", "value"): C.Scaled(-3)}
    assert correction.summary == "the mass reads as grams: divided by 1000"


def test_a_mass_and_inertia_in_grams_are_both_divided():
    """U002 with the tensor in g·m² as well: mass and the six entries scaled by 10⁻³."""
    mass, ixx, iyy, izz = FOREARM
    target = _target(f'<mass value="{mass * 1000:g}"/>'
                     f'{_inertia(ixx * 1000, iyy * 1000, izz * 1000)}')
    correction = C.correct(target, target.finding("U002", "l", "m"))
    assert isinstance(correction, C.Correction)
    assert correction.values == {("mass", "value"): C.Scaled(-3),
                                 **{("inertia", n): C.Scaled(-3) for n in C.INERTIA}}
    assert "the inertia as g·m²" in correction.summary


def test_grams_are_refused_when_the_numbers_do_not_read_so():
    """U002 on the real forearm (2.3 kg, nothing reads as grams), and on a mass of
    exactly 1000 with a 1 kg, 0.1 m cube's moments (as grams a 1000 kg/m³ cube, but a
    power of ten is a placeholder, not a weighing): refusals with the reason."""
    mass, ixx, iyy, izz = FOREARM
    plain = _target(f'<mass value="{mass}"/>{_inertia(ixx, iyy, izz)}')
    refusal = C.correct(plain, plain.finding("U002", "l", "m"))
    assert isinstance(refusal, C.Refusal) and "do not read as grams" in refusal.reason
    cube = 1.0 * (0.1**2 + 0.1**2) / 12
    placeholder = _target(f'<mass value="1000"/>{_inertia(cube, cube, cube)}')
    refusal = C.correct(placeholder, placeholder.finding("U002", "l", "m"))
    assert isinstance(refusal, C.Refusal)
    assert "exactly 1000 kg is a placeholder" in refusal.reason
    assert refusal.reason.endswith("; check the mass and the inertia")


CYLINDER = '<collision><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>'


def test_g002_writes_the_filled_cylinder_in_the_inertial_axes():
    """2 kg in a cylinder r = 0.04, L = 0.3 along z, centre of mass 0.05 m up its axis,
    <inertial> axes turned a quarter turn about x (their y is the link's z): iyy is
    m r²/2, ixx and izz m(3r² + L²)/12 plus m·0.05² (parallel axes), products exactly 0."""
    m, r, length, d = 2.0, 0.04, 0.3, 0.05
    target = _target(f'<origin xyz="0 0 {d}" rpy="{math.pi / 2!r} 0 0"/><mass value="{m}"/>'
                     f'{_inertia(1.0, 1.0, 1.0)}', CYLINDER)
    correction = C.correct(target, target.finding("G002", "l", "m"))
    tensor = _values(correction)
    across = m * (3 * r * r + length**2) / 12 + m * d * d
    np.testing.assert_allclose(np.diag(tensor), [across, m * r * r / 2, across], rtol=1e-9)
    assert tensor[0, 1] == tensor[0, 2] == tensor[1, 2] == 0.0
    density = m / (math.pi * r * r * length)
    assert isinstance(correction, C.Correction)
    assert correction.summary == (f"recomputed from its collision cylinder filled uniformly "
                                  f"with its 2 kg ({density:.3g} kg/m³)")


@pytest.mark.parametrize("mass, shapes, words", [
    (2.0, "", "its shapes give no inertia to compare with"),
    (2.0, '<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>'
          '<collision><origin xyz="0.05 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry>'
          '</collision>', "its collision shapes overlap"),
    (2e5, CYLINDER, "would be 1.33e+08 kg/m³, outside 10–30000 kg/m³"),
])
def test_g002_is_refused_when_the_shapes_are_not_the_body(mass, shapes, words):
    """No shapes, overlapping shapes (their inertias would count the shared volume
    twice), or a filling at an implausible density: refusals saying which."""
    target = _target(f'<mass value="{mass:g}"/>{_inertia(1.0, 1.0, 1.0)}', shapes)
    refusal = C.correct(target, target.finding("G002", "l", "m"))
    assert isinstance(refusal, C.Refusal) and words in refusal.reason


def test_the_first_geometry_source_that_answers_is_used(monkeypatch):
    """GEOMETRY_SOURCES are asked in order; one answering None is passed over."""
    tensor = np.diag([1.0, 2.0, 3.0]) * 1e-3
    filled = Filled("visual", "mesh", tensor, 1000.0, np.zeros(3), np.ones(3), False)
    asked: list[str] = []

    def silent(target, link):  # type: ignore[no-untyped-def]
        asked.append("silent")

    def answering(target, link):  # type: ignore[no-untyped-def]
        asked.append("answering")
        return filled

    monkeypatch.setattr(C, "GEOMETRY_SOURCES", (silent, answering))
    target = _target(f'<mass value="1"/>{_inertia(1.0, 1.0, 1.0)}')
    correction = C.correct(target, target.finding("G002", "l", "m"))
    np.testing.assert_array_equal(_values(correction), tensor)
    assert asked == ["silent", "answering"]


def test_a_slightly_broken_triangle_is_moved_just_inside():
    """I003 with J1 + J2 short of J3 by 0.1 % of it: the same (diagonal) axes, moments
    obeying J1 + J2 − J3 ≥ 1e-3 × trace, each moved by under 1 % of the largest."""
    target = _target(f'<mass value="1"/>{_inertia(0.004, 0.006, 0.01001)}')
    correction = C.correct(target, target.finding("I003", "l", "m"))
    tensor = _values(correction)
    assert np.count_nonzero(tensor - np.diag(np.diag(tensor))) == 0
    j1, j2, j3 = np.diag(tensor)
    assert j1 + j2 - j3 >= C.MARGIN * (j1 + j2 + j3) * (1 - 1e-9)
    assert np.abs(np.diag(tensor) - [0.004, 0.006, 0.01001]).max() <= C.SLIGHT * 0.01001
    assert isinstance(correction, C.Correction)
    assert correction.summary.startswith("the nearest valid tensor, same principal axes: "
                                         "moments 0.004, 0.006, 0.01001 → ")


def test_a_slightly_negative_moment_is_corrected_about_the_same_axes():
    """I002 on a tensor with products (axes not the link's): the moment −1e-5 of a 0.01
    tensor moves up, the eigenvectors stay those of the given tensor."""
    rotation = np.array([[np.cos(0.4), -np.sin(0.4), 0], [np.sin(0.4), np.cos(0.4), 0],
                         [0, 0, 1]])
    given = rotation @ np.diag([-1e-5, 0.01, 0.01]) @ rotation.T
    target = _target(f'<mass value="1"/>{_inertia(given[0, 0], given[1, 1], 0.01, given[0, 1])}')
    tensor = _values(C.correct(target, target.finding("I002", "l", "m")))
    moments, axes = np.linalg.eigh(tensor)
    assert moments[0] > 0 and moments[0] <= C.SLIGHT * 0.01
    assert abs(axes[:, 0] @ rotation[:, 0]) == pytest.approx(1.0, abs=1e-9)


def test_a_badly_broken_tensor_is_refused_with_how_far_it_would_move():
    """J3 twice J1 + J2: the nearest valid tensor moves a moment by far more than 1 %."""
    target = _target(f'<mass value="1"/>{_inertia(0.002, 0.003, 0.01)}')
    refusal = C.correct(target, target.finding("I003", "l", "m"))
    assert isinstance(refusal, C.Refusal)
    assert "of the largest, more than the 1% rounding or an export slip" in refusal.reason
    assert refusal.reason.endswith("recompute the tensor")


def test_tensor_values_are_the_six_entries_with_noise_written_as_zero():
    """Entries in URDF order from the symmetric matrix; those under 1e-12 of the largest
    moment become exact zeros, others are kept as they are."""
    tensor = np.array([[2.0, 3e-13, -0.5], [3e-13, 4.0, 1e-11], [-0.5, 1e-11, 8.0]])
    values = C.tensor_values(tensor)
    assert list(values) == [("inertia", name) for name in C.INERTIA]
    assert [v.value for v in values.values()] == [2.0, 0.0, -0.5, 4.0, 1e-11, 8.0]
