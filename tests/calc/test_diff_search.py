"""The search of `robodyn diff` (calc/diff_search.py): batched g and its analytic
derivative against the two-link arm's closed form, the box-bounded climb on functions
whose maxima are known, the canonical joint order and the pairing of old and new joints,
and each joint's worst |Δg| against the closed form of a heavier forearm and of a new
elbow."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.calc.diff_search import (
    Pairing,
    canonical,
    climb,
    gravity_and_derivative,
    gravity_batch,
    worst_deltas,
)
from robodyn.checks.sampling import sample_positions
from robodyn.description.load import parse_description
from robodyn.model import build_model

from support import sample

G = 9.81
ARM = sample("two_link_arm").read_text()


def _arm(text: str = ARM):  # type: ignore[no-untyped-def]
    return build_model(parse_description(text.encode(), "two_link_arm.urdf"))


def _closed_form(q: np.ndarray, m2: float = 0.5) -> np.ndarray:
    """The two-link arm's g (…, 2) [N·m]: masses m1 = 1 kg at l1 = 1 m, m2 at 0.8 m
    beyond, angles from the horizontal."""
    q1, q2 = np.moveaxis(np.asarray(q, dtype=float), -1, 0)
    return np.stack([G * ((1.0 + m2) * np.cos(q1) + 0.8 * m2 * np.cos(q1 + q2)),
                     G * 0.8 * m2 * np.cos(q1 + q2)], axis=-1)


@pytest.fixture(scope="module")
def arm():  # type: ignore[no-untyped-def]
    return _arm()


def test_gravity_batch_is_the_closed_form(arm, rng):
    """g at 50 poses in one call is the closed form at each; one pose gives one row."""
    poses = rng.uniform(-3, 3, (50, 2))
    np.testing.assert_allclose(gravity_batch(arm, poses), _closed_form(poses), atol=1e-12)
    np.testing.assert_allclose(gravity_batch(arm, [0.0, 0.0]), [[18.639, 3.924]],
                               rtol=1e-12)


def test_gravity_and_derivative_are_the_closed_forms(arm):
    """g and ∂g/∂q: ∂g1/∂q1 = −g (1.5 sin q1 + 0.4 sin(q1 + q2)), ∂g1/∂q2 = ∂g2/∂q1 =
    ∂g2/∂q2 = −0.4 g sin(q1 + q2)."""
    q = np.array([0.3, -1.2])
    g, derivative = gravity_and_derivative(arm, q)
    np.testing.assert_allclose(g, _closed_form(q), atol=1e-12)
    s1, s12 = np.sin(q[0]), np.sin(q.sum())
    np.testing.assert_allclose(derivative, [[-G * (1.5 * s1 + 0.4 * s12), -0.4 * G * s12],
                                            [-0.4 * G * s12, -0.4 * G * s12]], atol=1e-12)


def _bowl(centre: np.ndarray):  # type: ignore[no-untyped-def]
    """−|x − centre|², highest (0) at `centre`, with its gradient."""
    def f(x: np.ndarray) -> tuple[float, np.ndarray]:
        return -float(np.sum((x - centre) ** 2)), -2 * (x - centre)
    return f


def test_climb_finds_an_inside_maximum_and_stops_at_the_box():
    """From a corner, the climb reaches a maximum inside the box; one outside it ends on
    the box's nearest face, the free coordinate at its optimum."""
    lower, upper = np.array([-1.0, -1.0]), np.array([1.0, 1.0])
    x, value = climb(_bowl(np.array([0.3, -0.2])), np.array([-1.0, 1.0]), lower, upper)
    np.testing.assert_allclose(x, [0.3, -0.2], atol=1e-6)
    assert value == pytest.approx(0.0, abs=1e-10)
    x, value = climb(_bowl(np.array([2.0, 0.5])), np.zeros(2), lower, upper)
    np.testing.assert_allclose(x, [1.0, 0.5], atol=1e-6)
    assert value == pytest.approx(-1.0, abs=1e-9)


def test_climb_starts_inside_the_box_and_never_goes_down():
    """A start outside the box is clipped into it; a function that is NaN everywhere but
    the start (a failed search) gives back the start and its value."""
    lower, upper = np.zeros(2), np.ones(2)

    def spike(x: np.ndarray) -> tuple[float, np.ndarray]:
        if np.allclose(x, [1.0, 0.0]):
            return 5.0, np.array([1.0, -1.0])
        return float("nan"), np.full(2, np.nan)

    x, value = climb(spike, np.array([3.0, -2.0]), lower, upper)
    np.testing.assert_array_equal(x, [1.0, 0.0])
    assert value == 5.0


def test_climb_leaves_huge_bounds_open():
    """Bounds of ±1e300 (a joint without a usable limit) are no bounds: the climb
    reaches a maximum at 50 without overflowing."""
    x, _ = climb(_bowl(np.array([50.0])), np.array([0.0]), np.array([-1e300]),
                 np.array([1e300]))
    np.testing.assert_allclose(x, [50.0], atol=1e-5)



def _swapped() -> str:
    """The arm with its joint elements in the other order (elbow written first), and a
    1 kg finger on link2 whose joint follows the shoulder (q = q_shoulder)."""
    start, middle = ARM.index('  <joint name="shoulder"'), ARM.index('  <joint name="elbow"')
    end = ARM.index('  <joint name="tip_joint"')
    finger = ('  <link name="finger"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>'
              '<inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>'
              '</inertial></link>\n  <joint name="finger_joint" type="revolute">'
              '<parent link="link2"/><child link="finger"/><origin xyz="0.8 0 0"/>'
              '<axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>'
              '<mimic joint="shoulder"/></joint>\n')
    return ARM[:start] + ARM[middle:end] + ARM[start:middle] + finger + ARM[end:]


def test_canonical_is_the_robot_itself_in_pinocchios_order(arm):
    """The arm's file order is Pinocchio's: the same robot, the identity order."""
    view = canonical(arm)
    assert view.robot is arm
    np.testing.assert_array_equal(view.order, [0, 1])


def test_canonical_reorders_joints_and_mimic_drivers(rng):
    """Elbow written first: the view's joints are shoulder, elbow; its g at poses by its
    own order, mapped back by `user`, is the robot's own at the same poses; the finger
    still follows the shoulder (its driver index moved with it)."""
    robot = _arm(_swapped())
    assert robot.names == ["elbow", "shoulder"]
    view = canonical(robot)
    assert view.robot.names == ["shoulder", "elbow"]
    np.testing.assert_array_equal(view.order, [1, 0])
    (mimic,) = view.robot.mimics
    assert view.robot.names[mimic.driver] == "shoulder"
    poses = rng.uniform(-2, 2, (20, 2))
    np.testing.assert_allclose(view.user(gravity_batch(view.robot, poses)),
                               gravity_batch(robot, view.user(poses)), atol=1e-12)
    assert view.robot.model is robot.model


def test_pairing_places_new_poses_on_the_old_robot():
    """mapping (2, −1, 0): new joint 0 is old 2, new 1 is new, new 2 is old 0; old joint
    1 is held at its value; gradients by old joints map back, 0 for the new joint."""
    pairing = Pairing(np.array([2, -1, 0]), np.array([0.1, 0.2, 0.3]))
    np.testing.assert_array_equal(pairing.matched, [0, 2])
    np.testing.assert_array_equal(pairing.old_poses(np.array([1.0, 2.0, 3.0])),
                                  [3.0, 0.2, 1.0])
    many = pairing.old_poses(np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]))
    np.testing.assert_array_equal(many, [[3.0, 0.2, 1.0], [6.0, 0.2, 4.0]])
    np.testing.assert_array_equal(pairing.new_gradient(np.array([7.0, 8.0, 9.0])),
                                  [9.0, 0.0, 7.0])
    np.testing.assert_array_equal(pairing.held, [0.1, 0.2, 0.3])  # untouched


def _search(old, new, pairing):  # type: ignore[no-untyped-def]
    poses = sample_positions(new, 64, 0)
    g_new, g_old = gravity_batch(new, poses), gravity_batch(old, pairing.old_poses(poses))
    return worst_deltas(old, new, pairing, poses, g_new, g_old), g_old


def test_a_heavier_forearm_gives_the_closed_form_worst(arm):
    """link2 0.5 → 1 kg: Δg = 0.5 g (cos q1 + 0.8 cos(q1 + q2), 0.8 cos(q1 + q2)), at most
    0.5 g · 1.8 = 8.829 N·m and 0.5 g · 0.8 = 3.924 N·m; each worst is the closed form's
    Δ at its own pose, one climb per joint, relative to the joint's largest sampled g."""
    heavier = _arm(ARM.replace('<mass value="0.5"/>', '<mass value="1.0"/>'))
    (worst, climbs), g_old = _search(arm, heavier, Pairing(np.arange(2), np.zeros(2)))
    assert [w.joint for w in worst] == ["shoulder", "elbow"] and climbs == 2
    for j, (item, peak) in enumerate(zip(worst, (0.5 * G * 1.8, 0.5 * G * 0.8),
                                         strict=True)):
        assert abs(item.delta) == pytest.approx(peak, rel=1e-7)
        delta = _closed_form(np.array(item.q), 1.0) - _closed_form(np.array(item.q))
        assert item.delta == pytest.approx(delta[j], rel=1e-9)
        assert item.relative == pytest.approx(abs(item.delta) / np.abs(g_old[:, j]).max())


def test_a_new_elbow_is_searched_against_the_old_rigid_arm():
    """The old arm's elbow was fixed at 0: the shoulder's Δg = 0.4 g (cos(q1 + q2) − cos
    q1) peaks at 0.8 g with q2 at its ±3.14159 limit; the new elbow gets no entry."""
    rigid = _arm(ARM.replace('<joint name="elbow" type="revolute">',
                             '<joint name="elbow" type="fixed">'))
    new = _arm()
    (worst, climbs), _ = _search(rigid, new, Pairing(np.array([0, -1]), np.zeros(1)))
    (shoulder,) = worst
    assert shoulder.joint == "shoulder" and climbs == 1
    assert abs(shoulder.delta) == pytest.approx(0.8 * G, rel=1e-9)
    assert abs(shoulder.q[1]) == pytest.approx(3.14159, abs=1e-9)


def test_a_change_at_rounding_level_is_no_delta_and_no_climb(arm):
    """The same robot on both sides, or the forearm's mass changed in its 13th digit
    (|Δg| ≈ 1e-12 N·m, below 1e-12 of the largest |g|): every worst Δg is 0, relative 0,
    no climb run."""
    for other in (ARM, ARM.replace('<mass value="0.5"/>', '<mass value="0.5000000000001"/>')):
        (worst, climbs), _ = _search(arm, _arm(other), Pairing(np.arange(2), np.zeros(2)))
        assert climbs == 0
        assert [(w.delta, w.relative) for w in worst] == [(0.0, 0.0), (0.0, 0.0)]
