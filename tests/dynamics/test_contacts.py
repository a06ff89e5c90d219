"""Friction cones about the ground's normal, and contacts a state moves.

Closed forms: a robot standing at rest on flat ground under gravity g carries −m g in its
feet; along the ground's normal n the feet push m |g·n| in all and tangentially m |g_t|,
so any distribution has some foot with |f_t|/f_n ≥ |g_t|/|g·n|, and parallel forces
(each along −g) reach it whenever the line of gravity through the CoM meets the support
polygon: the least μ is |g_t|/|g·n| exactly. A base translating with the joints still
moves every foot with it: J q̇ = ṗ_base and J q̈ + J̇ q̇ = p̈_base.
"""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.api import load
from robodyn.dynamics.contacts import Contact
from robodyn.errors import InputError

from support import DATA, corpus_dir, corpus_urdf

SOLO = "solo_description/robots/solo12.urdf"
FEET = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]
TILTED = np.array([0.0, -3.0, -9.34])  # [m/s²]
QUADRUPED_FEET = ["FL_foot", "FR_foot", "HL_foot", "HR_foot"]
STANCE = [0.6, -1.2] * 4


def _solo(gravity=TILTED):
    """solo12 floating under `gravity`, and its SRDF standing stance (q, base pose)."""
    from robodyn.description.stance import read_stance

    robot = load(str(corpus_urdf(SOLO)), base="floating",
                 gravity=" ".join(f"{v:g}" for v in gravity))
    stance = read_stance(str(corpus_dir() / "solo_description/srdf/solo.srdf"), "standing")
    q = [stance.joints.get(name, 0.0) for name in robot.joints]
    return robot, q, stance.base


def test_tilted_gravity_on_flat_ground_needs_its_tangent_ratio():
    """solo12 on flat ground, g = (0, −3, −9.34): not held at μ = 0.2 (it was 'held', judged
    about −g), the least μ is 3/9.34 = 0.3212 to 1e-5, held at μ = 0.33."""
    robot, q, pose = _solo()
    low = robot.gravity(q, base_pose=pose, contacts=FEET, friction_coefficient=0.2)
    assert low.info["held"] is False
    assert low.info["least_friction_coefficient"] == pytest.approx(3 / 9.34, rel=1e-5)
    assert any("not held" in w and "0.3212" in w for w in low.warnings)
    assert all(c["normal"] == [0.0, 0.0, 1.0] for c in low.info["contacts"])
    weight = 2.5 * 9.34  # [N] along the ground's normal
    assert sum(c["normal_force"] for c in low.info["contacts"]) == pytest.approx(weight,
                                                                                rel=1e-4)
    high = robot.gravity(q, base_pose=pose, contacts=FEET, friction_coefficient=0.33)
    assert high.info["held"] is True


def test_ground_perpendicular_to_gravity_needs_no_friction():
    """The ground's normal along −g (FRAME@NX,NY,NZ): the least μ is 0, held at μ = 0."""
    robot, q, pose = _solo()
    normal = ",".join(f"{v:g}" for v in -TILTED)
    result = robot.gravity(q, base_pose=pose, contacts=[f"{f}@{normal}" for f in FEET],
                           friction_coefficient=0.0)
    assert result.info["held"] is True
    assert result.info["least_friction_coefficient"] == pytest.approx(0.0, abs=1e-6)


def test_the_torque_range_holds_every_valid_distribution():
    """Upright gravity, μ = 0.5: the minimum-norm τ and τ of distributions made inside the
    cones by hand (minimum norm plus null-space moves, checked with the exact cone) all
    lie within each joint's reported range, which is not a point."""
    import pinocchio as pin

    from robodyn.dynamics.contacts import jacobian

    robot, q, pose = _solo(np.array([0.0, 0.0, -9.81]))
    result = robot.gravity(q, base_pose=pose, contacts=FEET, friction_coefficient=0.5)
    ranges = np.array(list(result.info["torque_range"]["joints"].values()), dtype=float)
    tau = result.columns[0].values
    assert np.all(ranges[:, 0] <= tau + 1e-9) and np.all(tau <= ranges[:, 1] + 1e-9)
    assert (ranges[:, 1] - ranges[:, 0]).max() > 0.1
    model = robot.model
    config = model.configuration(np.asarray(q), np.asarray(pose))
    full = np.array(pin.computeGeneralizedGravity(model.model, model.data, config))
    J = jacobian(model, config, [Contact(f) for f in FEET])
    A = J[:, :6].T
    f0 = np.linalg.lstsq(A, full[:6], rcond=None)[0]
    null = np.linalg.svd(A)[2][6:].T
    rng = np.random.default_rng(1)
    tried = 0
    for _ in range(200):
        f = f0 + null @ rng.normal(size=null.shape[1]) * 2.0
        parts = f.reshape(4, 3)
        if not np.all(np.linalg.norm(parts[:, :2], axis=1) <= 0.5 * parts[:, 2]):
            continue
        tried += 1
        moved = model.reduce(full - J.T @ f)
        assert np.all(ranges[:, 0] <= moved + 1e-7) and np.all(moved <= ranges[:, 1] + 1e-7)
    assert tried > 10


def test_the_frame_normal_follows_the_feet():
    """FRAME@frame takes the frame's own z axis at the pose (Pinocchio's oMf), world axes."""
    import pinocchio as pin

    robot, q, pose = _solo()
    result = robot.gravity(q, base_pose=pose, contacts=[f"{f}@frame" for f in FEET],
                           friction_coefficient=0.2)
    model = robot.model
    pin.framesForwardKinematics(model.model, model.data,
                                model.configuration(np.asarray(q), np.asarray(pose)))
    for contact in result.info["contacts"]:
        axis = model.data.oMf[model.model.getFrameId(contact["frame"])].rotation[:, 2]
        assert np.allclose(contact["normal"], axis, atol=1e-12)
        force = np.array(contact["force"])
        assert contact["normal_force"] == pytest.approx(float(axis @ force), abs=1e-12)


@pytest.mark.parametrize("text", ["FL_FOOT@0,0,0", "FL_FOOT@1,2", "FL_FOOT@up"])
def test_a_bad_normal_is_refused(text):
    """A normal that is not 3 finite numbers with a length is an input error."""
    with pytest.raises(InputError, match="normal"):
        Contact.parse(text)


def test_the_simulated_summary_measures_along_the_ground_normal():
    """The standing quadruped under tilted gravity (held by the bilateral contacts): the
    normal forces sum to m·9.34 (along +z), not m·|g|."""
    robot = load("quadruped", base="floating", gravity="0 -3 -9.34", friction=False)
    result = robot.simulate(STANCE, base_pose="0 0 0.35 0 0 0", contacts=QUADRUPED_FEET,
                            controller="gravity", duration=0.01)
    sums = result.info["contact_forces"]["normal_force_sum"]
    assert sums == pytest.approx([9.8 * 9.34] * 2, rel=1e-6)


def test_a_base_acceleration_violates_the_contacts():
    """inverse with the base accelerated by (1, 0, 0) m/s² and moving at (0.5, 0, 0) m/s,
    joints still: every foot moves with the base, J q̇ = (0.5, 0, 0), J q̈ + J̇ q̇ =
    (1, 0, 0); a warning says so and the JSON records it."""
    robot = load("quadruped", base="floating")
    result = robot.inverse(STANCE, base_pose="0 0 0.35 0 0 0", base_twist="0.5 0 0 0 0 0",
                           base_acc="1 0 0 0 0 0", contacts=QUADRUPED_FEET)
    motion = result.info["contact_motion"]
    assert motion["violated"] is True
    for contact in motion["contacts"]:
        assert contact["velocity"] == pytest.approx([0.5, 0, 0], abs=1e-12)
        assert contact["acceleration"] == pytest.approx([1, 0, 0], abs=1e-12)
    assert sum("is violated" in w for w in result.warnings) == 4


def test_a_state_at_rest_keeps_the_contacts():
    """At rest no contact moves: nothing is violated and nothing warns of it."""
    robot = load("quadruped", base="floating")
    result = robot.inverse(STANCE, base_pose="0 0 0.35 0 0 0", contacts=QUADRUPED_FEET)
    assert result.info["contact_motion"]["violated"] is False
    assert not any("violated" in w for w in result.warnings)


def test_a_6d_contact_reports_its_turning():
    """A spinning base (ω = (0, 0, 2) rad/s) turns a 6d contact: angular velocity (0, 0, 2)."""
    robot = load("quadruped", base="floating")
    result = robot.inverse(STANCE, base_pose="0 0 0.35 0 0 0", base_twist="0 0 0 0 0 2",
                           contacts=["FL_foot:6d", "HR_foot:6d"])
    for contact in result.info["contact_motion"]["contacts"]:
        assert contact["angular_velocity"] == pytest.approx([0, 0, 2], abs=1e-12)


def test_a_run_that_moves_its_contacts_says_so(tmp_path):
    """The box on four feet over a run whose base slides with x = ½ t² (1 m/s²): every
    foot moves with it (peak speed 0.3 m/s at t = 0.3 s, acceleration 1 m/s²), a warning
    counts the rows; the same run held still moves nothing."""

    box = str(DATA / "box4.urdf")
    robot = load(box, base="floating")
    t = [float(v) for v in np.linspace(0.0, 0.3, 31)]
    rows = "\n".join(f"{v!r},{0.5 * v * v!r},0,0,0,0,0" for v in t)
    header = "t,base_x,base_y,base_z,base_roll,base_pitch,base_yaw\n"
    sliding = tmp_path / "slide.csv"
    sliding.write_text(header + rows + "\n")
    result = robot.inverse_trajectory(str(sliding), contacts=QUADRUPED_FEET)
    assert result.info["contacts_moved"] == len(t)
    for contact in result.info["contacts"]:
        assert contact["peak_speed"] == pytest.approx(0.3, rel=1e-6)
        assert contact["peak_acceleration"] == pytest.approx(1.0, rel=1e-6)
    assert any("moves a contact frame" in w for w in result.warnings)
    still = tmp_path / "still.csv"
    still.write_text(header + "\n".join(f"{v!r},0,0,0,0,0,0" for v in t) + "\n")
    quiet = robot.inverse_trajectory(str(still), contacts=QUADRUPED_FEET)
    assert quiet.info["contacts_moved"] == 0
    assert not any("moves a contact frame" in w for w in quiet.warnings)


def test_forward_warns_of_a_contact_the_state_moves():
    """forward on contacts with the base moving at (0.2, 0, 0) m/s: each foot moves with it
    (J q̇ = (0.2, 0, 0)), a warning per foot; at rest, none."""
    robot = load("quadruped", base="floating")
    moving = robot.forward(STANCE, base_pose="0 0 0.35 0 0 0", base_twist="0.2 0 0 0 0 0",
                           contacts=QUADRUPED_FEET)
    assert sum("moves at 0.2 m/s" in w for w in moving.warnings) == 4
    still = robot.forward(STANCE, base_pose="0 0 0.35 0 0 0", contacts=QUADRUPED_FEET)
    assert not any("moves at" in w for w in still.warnings)


def test_gravity_far_from_the_ground_normal_is_a_warning():
    """A y-up world (g = (0, −9.81, 0)) with the default ground +z: a warning names the
    contacts and --contact-normal; with @0,1,0 the warning goes and the input records it."""
    robot, q, pose = _solo(np.array([0.0, -9.81, 0.0]))
    result = robot.gravity(q, base_pose=pose, contacts=FEET)
    assert any("more than 45°" in w and "--contact-normal" in w for w in result.warnings)
    given = robot.gravity(q, base_pose=pose, contacts=[f"{f}@0,1,0" for f in FEET])
    assert not any("more than 45°" in w for w in given.warnings)
    assert given.inputs["contacts"][0] == "FL_FOOT:point@0,1,0"


def test_zero_gravity_leaves_every_contact_unloaded():
    """g = 0 at rest: no force anywhere (0/0 friction ratios), so each contact is unloaded,
    neither pulling nor slipping, and the stance is held with no reason to warn."""
    robot, q, pose = _solo(np.zeros(3))
    result = robot.gravity(q, base_pose=pose, contacts=FEET)
    assert result.info["held"] is True
    for contact in result.info["contacts"]:
        assert contact["force"] == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
        assert contact["unloaded"] is True and contact["slips"] is False
        assert contact["friction_ratio"] is None
    assert not any("slip" in w or "pull" in w for w in result.warnings)
    assert "slip" not in result.info.get("reason", "")


def test_redundant_contacts_a_state_moves_apart_are_refused():
    """The quadruped's legs swing fore and aft only, so its four held feet keep their
    lateral spacing rigidly (the contacts are redundant). Yawing at 0.5 rad/s, the feet
    move on circles about the trunk: keeping each foot's velocity (J q̈ + J̇ q̇ = 0) would
    need the left and right feet to stop accelerating towards each other, which no q̈
    does — forward and simulate say the contacts conflict (exit 3) instead of giving
    the 10⁴ N internal forces the proximal solver reaches; a base translating at 0.2 m/s
    (every foot with it) and one at rest still solve, to rounding."""
    from robodyn.errors import ModelError

    robot = load("quadruped", base="floating")
    with pytest.raises(ModelError, match=r"FL_foot.*conflict.*J q̈ \+ J̇ q̇"):
        robot.forward(STANCE, base_pose="0 0 0.35 0 0 0", base_twist="0 0 0 0 0 0.5",
                      contacts=QUADRUPED_FEET)
    with pytest.raises(ModelError, match="conflict"):
        robot.simulate(q0=STANCE, base_pose="0 0 0.35 0 0 0", base_twist="0 0 0 0 0 0.5",
                       contacts=QUADRUPED_FEET, duration=0.01)
    for twist in ["0.2 0 0 0 0 0", "0 0 0 0 0 0"]:
        result = robot.forward(STANCE, base_pose="0 0 0.35 0 0 0", base_twist=twist,
                               contacts=QUADRUPED_FEET)
        forces = np.concatenate([c["force"] for c in result.info["contacts"]])
        assert np.abs(forces).max() < 9.8 * 9.81  # no internal force beyond the weight


def _kkt(model, q, v, tau, frames):
    """q̈ and the minimum-norm forces of M q̈ + h = τ + Jᵀ λ, J q̈ = −J̇ q̇ for point
    contacts (LOCAL_WORLD_ALIGNED), from numpy's least squares on Pinocchio's M, h, J."""
    import pinocchio as pin

    data = model.createData()
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    h = pin.nonLinearEffects(model, data, q, v)
    pin.computeJointJacobians(model, data, q)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    ids = [model.getFrameId(frame) for frame in frames]
    J = np.vstack([pin.getFrameJacobian(model, data, i, pin.LOCAL_WORLD_ALIGNED)[:3]
                   for i in ids])
    gamma = np.concatenate([pin.getFrameClassicalAcceleration(
        model, data, i, pin.LOCAL_WORLD_ALIGNED).linear for i in ids])
    K = np.block([[M, J.T], [J, np.zeros((len(J), len(J)))]])
    solution = np.linalg.lstsq(K, np.r_[tau - h, -gamma], rcond=1e-12)[0]
    return solution[:model.nv], -solution[model.nv:], J


def test_redundant_contacts_give_the_exact_accelerations_and_minimum_norm_forces():
    """The quadruped's 2-joint legs on four point contacts: J (12 rows) has rank 11, so
    the contacts are redundant. At states that keep them (q̇ in J's null space) and
    random τ, q̈ and the forces equal the KKT system's least-squares solution (q̈ unique,
    λ of least norm) to 1e-10 relative. Pinocchio's proximal iterations at μ = 1e-3 missed
    q̈ by up to 4e-7 relative (their 500 iterations not converged), which drifted the
    README's stance's feet 7e-5 m in 0.3 s whatever the step."""
    import scipy.linalg

    from robodyn.dynamics.contacts import constrained_forward

    robot = load("quadruped", base="floating", friction=False).model
    contacts = [Contact(frame, "point") for frame in QUADRUPED_FEET]
    rng = np.random.default_rng(1)
    errors = []
    for _ in range(12):
        joints = np.array([0.5, -1.1, 0.6, -1.2, 0.6, -1.2, 0.7, -1.3]) + rng.normal(0, 0.1, 8)
        q = np.r_[0.0, 0.0, 0.35, 0.0, 0.0, 0.0, 1.0, joints]
        _, _, J = _kkt(robot.model, q, np.zeros(14), np.zeros(14), QUADRUPED_FEET)
        null = scipy.linalg.null_space(J)
        v = null @ rng.normal(0, 1, null.shape[1])
        tau = np.r_[np.zeros(6), rng.normal(0, 5, 8)]
        a_ref, f_ref, J = _kkt(robot.model, q, v, tau, QUADRUPED_FEET)
        assert np.linalg.matrix_rank(J) == 11
        a, forces, redundant = constrained_forward(robot, q, v, tau, contacts)
        assert redundant
        errors.append((np.abs(a - a_ref).max() / np.abs(a_ref).max(),
                       np.abs(forces - f_ref).max() / np.abs(f_ref).max()))
    worst_a, worst_f = np.max(errors, axis=0)
    assert worst_a < 1e-10 and worst_f < 1e-9, (worst_a, worst_f)
