"""A floating robot over a run (`dynamics.floating_run`) on the bundled quadruped: the
base's twist and acceleration against finite differences of Pinocchio's own
configurations (pin.difference), the base wrench at rest against the weight and the
centre of mass (pin.centerOfMass), and the contacts' forces, motion and warnings against
statics (Σ f = m g) and rigid motion (feet carried with the base)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.description.load import load_description
from robodyn.dynamics.contacts import Contact
from robodyn.dynamics.floating_run import FloatingRun, base_wrenches, whole_body_states
from robodyn.model import build_model
from robodyn.runs.windows import Chunk

FEET = [Contact(f"{leg}_foot") for leg in ("FL", "FR", "HL", "HR")]
STANCE = np.array([0.3, -0.6] * 4)  # knees bent a little


@pytest.fixture(scope="module")
def quadruped():  # type: ignore[no-untyped-def]
    """The bundled quadruped on a free-flyer: 8 joints, base frame trunk."""
    return build_model(load_description("quadruped"), base="floating")


def _weight(robot) -> float:  # type: ignore[no-untyped-def]
    return float(pin.computeTotalMass(robot.model)) * float(
        np.linalg.norm(robot.model.gravity.linear))


def _still(rows: int, pose=None, rate=None, rate2=None) -> Chunk:  # type: ignore[no-untyped-def]
    """Joints held at STANCE, the base at `pose` (or absent) with the given rates."""
    t = 0.1 * np.arange(rows)
    q = np.tile(STANCE, (rows, 1))
    base = None if pose is None else np.tile(pose, (rows, 1))
    zeros = np.zeros((rows, 7))
    return Chunk(t, q, np.zeros_like(q), np.zeros_like(q), None, base,
                 None if pose is None else (zeros if rate is None else np.tile(rate, (rows, 1))),
                 None if pose is None else (zeros if rate2 is None
                                            else np.tile(rate2, (rows, 1))))


def _tumbling(t: np.ndarray):  # type: ignore[no-untyped-def]
    """A base accelerating along a slant while it turns about a tilted axis at a growing
    rate, and the joints moving: poses (N, 7) with their exact first and second time
    derivatives, and joint q, q̇, q̈ (N, 8)."""
    axis = np.array([0.3, -0.4, 0.866])
    axis /= np.linalg.norm(axis)
    angle, rate, accel = 0.7 * t + 0.4 * t**2, 0.7 + 0.8 * t, np.full_like(t, 0.8)
    half = angle / 2
    quat = np.column_stack([np.outer(np.sin(half), axis), np.cos(half)])
    dquat = (rate / 2)[:, None] * np.column_stack([np.outer(np.cos(half), axis), -np.sin(half)])
    ddquat = ((accel / 2)[:, None] * np.column_stack([np.outer(np.cos(half), axis),
                                                      -np.sin(half)])
              - (rate**2 / 4)[:, None] * quat)
    start, speed, push = np.array([0.1, 0.2, 0.5]), np.array([0.5, -0.2, 0.3]), np.array(
        [0.0, 1.0, -2.0])
    position = start + np.outer(t, speed) + 0.5 * np.outer(t**2, push)
    velocity = speed + np.outer(t, push)
    pose = np.column_stack([position, quat])
    rates = np.column_stack([velocity, dquat])
    rates2 = np.column_stack([np.tile(push, (len(t), 1)), ddquat])
    w = 1.0 + 0.3 * np.arange(8)
    q = 0.4 * np.sin(np.outer(t, w))
    qd = 0.4 * w * np.cos(np.outer(t, w))
    qdd = -0.4 * w**2 * np.sin(np.outer(t, w))
    return pose, rates, rates2, q, qd, qdd


def test_without_base_poses_the_base_rests_at_the_origin(quadruped):
    """No pose columns: every configuration starts with the identity pose, the base's v
    and a are 0, the rotations are I, and the joints' rows are the chunk's."""
    chunk = _still(3)
    chunk.qd[:] = 0.5
    q, v, a, R = whole_body_states(quadruped, chunk)
    assert q.shape == (15, 3) and v.shape == (14, 3)
    np.testing.assert_array_equal(q[:7], np.tile([0, 0, 0, 0, 0, 0, 1.0], (3, 1)).T)
    np.testing.assert_array_equal(v[:6], 0.0)
    np.testing.assert_array_equal(a[:6], 0.0)
    np.testing.assert_array_equal(v[6:], 0.5)
    np.testing.assert_allclose(R, np.tile(np.eye(3), (3, 1, 1)), atol=0)


def test_the_base_twist_and_acceleration_are_pinocchios_derivatives(quadruped):
    """Tumbling and accelerating: v is the central difference of pin.difference of the
    configurations, and a the central difference of v itself (Pinocchio's free-flyer
    convention: base-axes components, differentiated)."""
    h = 1e-5
    t = np.array([0.3, 1.1])
    times = np.concatenate([t - h, t, t + h])
    pose, rates, rates2, jq, jqd, jqdd = _tumbling(times)
    chunk = Chunk(times, jq, jqd, jqdd, None, pose, rates, rates2)
    q, v, a, R = whole_body_states(quadruped, chunk)
    n = len(t)
    for k in range(n):
        before, here, after = k, n + k, 2 * n + k
        rate = pin.difference(quadruped.model, q[:, before], q[:, after]) / (2 * h)
        np.testing.assert_allclose(v[:, here], rate, rtol=0, atol=1e-8)
        np.testing.assert_allclose(a[:, here], (v[:, after] - v[:, before]) / (2 * h),
                                   rtol=0, atol=1e-6)
        np.testing.assert_allclose(R[here], pin.Quaternion(pose[here, 3:]).matrix(),
                                   atol=1e-12)


def test_base_wrenches_turn_base_axes_into_world_axes():
    """A base turned 90° about z: a base-axes force along x and moment along y are world
    y and −x; about the identity they are unchanged."""
    R = np.stack([np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), np.eye(3)])
    local = np.array([[2.0, 0.0, 0.0, 0.0, 3.0, 0.0], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]])
    np.testing.assert_allclose(base_wrenches(local, R),
                               [[0.0, 2.0, 0.0, -3.0, 0.0, 0.0], local[1]], atol=1e-15)


@pytest.mark.parametrize("tilt", [0.0, 0.6])
def test_a_base_at_rest_needs_the_weight_under_its_centre_of_mass(quadruped, tilt):
    """Held at rest, upright or rolled 0.6 rad: the world must push up by m·g, with a
    moment about the base origin of (c − p) × m g ẑ (c the centre of mass); the joints'
    torques are gravity's joint rows; the summary records peaks, RMS and the mass."""
    pose = np.r_[0.2, -0.1, 0.6, np.sin(tilt / 2), 0.0, 0.0, np.cos(tilt / 2)]
    body = FloatingRun(quadruped, [])
    assert body.columns == ["base_fx", "base_fy", "base_fz", "base_mx", "base_my", "base_mz"]
    chunk = _still(4, pose)
    tau, wrench = body.add(chunk, 1, pin.ModelPool(quadruped.model, 1))
    config = quadruped.configuration(STANCE, pose)
    com = pin.centerOfMass(quadruped.model, quadruped.model.createData(), config)
    up = np.array([0.0, 0.0, _weight(quadruped)])
    moment = np.cross(com - pose[:3], up)
    np.testing.assert_allclose(wrench, np.tile(np.r_[up, moment], (4, 1)), atol=1e-10)
    gravity = pin.computeGeneralizedGravity(quadruped.model, quadruped.model.createData(),
                                            config)
    np.testing.assert_allclose(tau, np.tile(quadruped.reduce(gravity), (4, 1)), atol=1e-10)
    info: dict = {}
    warnings: list[str] = []
    body.describe(info, warnings)
    assert warnings == [] and info["total_mass"] == pytest.approx(9.8)
    base = info["base"]
    assert base["frame"] == "trunk" and base["axes"] == "world"
    assert base["peak_force"] == pytest.approx(_weight(quadruped))
    assert base["rms_force"] == pytest.approx(_weight(quadruped))
    assert base["rms_moment"] == pytest.approx(np.linalg.norm(moment))
    assert base["peak_force_time"] == 0.0


def test_four_feet_carry_the_weight_of_a_robot_standing_still(quadruped):
    """Standing on four point contacts at rest: per row the feet's forces sum to (0, 0,
    m g), the base rows of what the joints get are 0, it is held, no frame moves."""
    pose = np.r_[0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0]
    body = FloatingRun(quadruped, FEET, friction_coefficient=0.8)
    assert body.columns[:4] == ["f_FL_foot_x", "f_FL_foot_y", "f_FL_foot_z", "f_FR_foot_x"]
    tau, forces = body.add(_still(3, pose), 1, pin.ModelPool(quadruped.model, 1))
    assert tau.shape == (3, 8) and forces.shape == (3, 12)
    np.testing.assert_allclose(forces.reshape(3, 4, 3).sum(axis=1),
                               np.tile([0.0, 0.0, _weight(quadruped)], (3, 1)), atol=1e-9)
    info: dict = {}
    warnings: list[str] = []
    body.describe(info, warnings)
    assert warnings == [] and info["held"] is True and info["contacts_moved"] == 0
    assert info["friction_coefficient"] == 0.8
    records = info["contacts"]
    assert [r["frame"] for r in records] == [c.frame for c in FEET]
    total = sum(r["min_normal_force"] for r in records)
    assert total == pytest.approx(_weight(quadruped))  # the same forces in every row
    assert all(r["peak_speed"] == 0.0 and r["peak_acceleration"] == 0.0 for r in records)


def test_a_base_carried_upward_moves_every_foot_and_is_warned_of(quadruped):
    """The base rising at 1 m/s with the joints still: each foot moves at 1 m/s in every
    row, the run says so from its first sample."""
    pose = np.r_[0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0]
    rate = np.r_[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    body = FloatingRun(quadruped, FEET)
    body.add(_still(3, pose, rate), 1, pin.ModelPool(quadruped.model, 1))
    info: dict = {}
    warnings: list[str] = []
    body.describe(info, warnings)
    assert info["contacts_moved"] == 3
    assert all(r["peak_speed"] == pytest.approx(1.0) for r in info["contacts"])
    assert warnings == ["the run moves a contact frame in 3 of 3 samples (first at t = 0 s; "
                        "peak speed 1 m/s, acceleration 0 m/s²): the contacts are violated, "
                        "so their forces are those of a different motion"]


def test_one_foot_cannot_hold_the_robot(quadruped):
    """A single point contact at rest: no force through the foot balances gravity's moment
    about it, so every row is unheld, and the warning says from when."""
    body = FloatingRun(quadruped, FEET[:1])
    body.add(_still(2, np.r_[0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0]), 1,
             pin.ModelPool(quadruped.model, 1))
    info: dict = {}
    warnings: list[str] = []
    body.describe(info, warnings)
    assert info["held"] is False and body.tally.unheld == 2
    assert any(w.startswith("the contacts cannot hold the robot in 2 of 2 samples (first at "
                            "t = 0 s)") for w in warnings)


def test_a_push_steeper_than_the_friction_cone_is_warned_of(quadruped):
    """The base accelerated sideways at 2 m/s²: the feet need a horizontal m·2 beside the
    vertical m·g, so some foot's friction ratio is at least 2/g, above μ = 0.1."""
    pose = np.r_[0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0]
    push = np.r_[2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    body = FloatingRun(quadruped, FEET, friction_coefficient=0.1)
    _, forces = body.add(_still(2, pose, rate2=push), 1, pin.ModelPool(quadruped.model, 1))
    g = float(np.linalg.norm(quadruped.model.gravity.linear))
    np.testing.assert_allclose(forces.reshape(2, 4, 3).sum(axis=1)[:, 0],
                               2.0 * _weight(quadruped) / g, rtol=1e-9)
    assert body.tally.peak_ratio.max() >= 2 / g * (1 - 1e-9)
    info: dict = {}
    warnings: list[str] = []
    body.describe(info, warnings)
    assert any(w.startswith("contact '") and "above μ = 0.1" in w for w in warnings)
