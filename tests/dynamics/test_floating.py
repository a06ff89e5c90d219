"""Floating bases and contacts against closed forms, Pinocchio's momentum and MuJoCo.

Closed forms: a box on four feet carries a quarter of its weight per foot; a two-link leg
standing on its flat foot needs the knee and hip torques a hand calculation gives. The
base wrench of a free-floating robot equals the rate of change of its momentum less its
weight. MuJoCo (free joint, contacts as equalities, de-regularised) gives the same base
wrench, contact forces and constrained accelerations. The example-robot-data legged
robots standing in their SRDF stances carry exactly their weight.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.api import load
from robodyn.cli import cli
from robodyn.description.stance import read_stance
from robodyn.dynamics.base import BaseState, pose_from
from robodyn.dynamics.contacts import Contact, balance

from mujoco_floating import contact_forces, floating_model, site_jacobian, state
from support import DATA, corpus_dir, corpus_urdf

G = 9.81
FEET = ["FL_foot", "FR_foot", "HL_foot", "HR_foot"]


def _box(**kwargs):
    return load(str(DATA / "box4.urdf"), base="floating", **kwargs)


# ------------------------------------------------------------------ closed forms

@pytest.mark.parametrize("yaw", [0.0, 0.8])
def test_a_box_on_four_feet_carries_a_quarter_of_its_weight_on_each(yaw):
    """4 kg on four feet at its corners: each foot 9.81 N up, no friction, nothing left."""
    result = _box().gravity(q=[], base_pose=[0, 0, 0.05, 0, 0, yaw], contacts=FEET)
    for contact in result.info["contacts"]:
        np.testing.assert_allclose(contact["force"], [0, 0, 4 * G / 4], atol=1e-12)
        assert contact["friction_ratio"] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(result.info["base"]["wrench"], 0.0, atol=1e-12)
    assert result.info["held"] is True and result.info["total_mass"] == 4.0


def test_three_feet_share_by_the_lever_rule():
    """FL, FR, HL: the centre of mass is on the FR–HL diagonal, so FL carries nothing."""
    result = _box().gravity(q=[], contacts=["FL_foot", "FR_foot", "HL_foot"])
    normals = [c["normal_force"] for c in result.info["contacts"]]
    np.testing.assert_allclose(normals, [0.0, 2 * G, 2 * G], atol=1e-12)


def test_two_front_feet_cannot_hold_the_box():
    """On its front feet only, the box tips: not held, the wrench left over is said."""
    result = _box().gravity(q=[], contacts=["FL_foot", "FR_foot"])
    assert result.info["held"] is False and "tip or fall" in result.info["reason"]
    assert any("not held" in w for w in result.warnings)
    assert abs(result.info["base"]["wrench"][4]) > 1.0  # a pitching moment is left over


def test_a_contact_that_must_pull_is_reported():
    """FL, FR and a nose ahead of them: balance needs the nose to pull; no push-only forces."""
    result = _box().gravity(q=[], contacts=["FL_foot", "FR_foot", "nose"])
    nose = result.info["contacts"][2]
    assert nose["normal_force"] == pytest.approx(-4 * G, rel=1e-9)
    assert nose["friction_ratio"] is None
    assert result.info["held"] is False and "pulling at nose" in result.info["reason"]


def _leg_hand_calculation():
    """Knee and hip torques of leg2 standing on its foot: moments of the bodies above."""
    import pinocchio as pin

    robot = load(str(DATA / "leg2.urdf"), base="floating")
    pose = pose_from(np.array([0, 0, 1.0, 0, 0.1, 0.3]))
    q = robot.model.configuration(np.array([0.5, -0.9]), pose)
    model, data = robot.model.model, robot.model.data
    pin.forwardKinematics(model, data, q)
    gravity = np.array([0, 0, -G])
    centres, hip, knee = {}, model.getJointId("hip_pitch"), model.getJointId("knee")
    for body in ("hip", "thigh"):
        inertia = model.inertias[1 if body == "hip" else hip]
        joint = 1 if body == "hip" else hip
        centres[body] = (data.oMi[joint].act(inertia.lever), inertia.mass)
    axis = data.oMi[knee].rotation[:, 1]
    r_knee, r_hip = data.oMi[knee].translation, data.oMi[hip].translation
    tau_knee = sum(np.cross(c - r_knee, m * gravity) for c, m in centres.values()) @ axis
    tau_hip = np.cross(centres["hip"][0] - r_hip, centres["hip"][1] * gravity) @ axis
    return robot, pose, tau_hip, tau_knee


def test_a_leg_standing_on_its_foot_needs_the_hand_calculated_torques():
    """A 2-link leg on a flat (6d) foot: τ_knee, τ_hip equal the moments of the weight of
    what stands on them about their axes (15.734190109 and 2.440247715 N·m here)."""
    robot, pose, tau_hip, tau_knee = _leg_hand_calculation()
    result = robot.gravity(q=[0.5, -0.9], base_pose=pose, contacts=["foot:6d"])
    assert result.info["held"] is True
    np.testing.assert_allclose(result["tau"], [tau_hip, tau_knee], atol=1e-12)
    assert abs(tau_knee) == pytest.approx(15.734190109, abs=1e-9)
    assert abs(tau_hip) == pytest.approx(2.440247715, abs=1e-9)
    np.testing.assert_allclose(result.info["contacts"][0]["force"], [0, 0, 8 * G], atol=1e-9)


def test_a_leg_on_a_point_foot_tips_over():
    """The same leg on a point foot, its centre of mass not above it: not held."""
    robot, pose, _, _ = _leg_hand_calculation()
    result = robot.gravity(q=[0.5, -0.9], base_pose=pose, contacts=["foot"])
    assert result.info["held"] is False


# ------------------------------------------------------------------ momentum and MuJoCo

ROBOTS = ["solo_description/robots/solo12.urdf", "talos_data/robots/talos_reduced.urdf",
          "go2_description/urdf/go2.urdf"]


@pytest.mark.parametrize("path", ROBOTS, ids=lambda p: Path(p).stem)
def test_base_wrench_is_the_rate_of_change_of_momentum_less_the_weight(path, rng):
    """No contacts: the base wrench (moved to the CoM) = dh/dt − m g, at random states."""
    import pinocchio as pin

    robot = load(str(corpus_urdf(path)), base="floating", friction=False)
    n = len(robot.joints)
    for _ in range(3):
        base = BaseState(pose_from(np.r_[rng.normal(size=3), rng.uniform(-1, 1, 3)]),
                         rng.normal(size=6), rng.normal(size=6))
        q, v, a = rng.uniform(-0.5, 0.5, n), rng.normal(size=n), rng.normal(size=n)
        result = robot.inverse(q, v, a, base_pose=base.pose, base_twist=base.twist,
                               base_acc=base.acceleration)
        wrench = np.array(result.info["base"]["wrench"])
        model, data = robot.model.model, robot.model.data
        q_full = robot.model.configuration(q, base.pose)
        from robodyn.dynamics.base import full_acceleration, full_velocity

        v_full, a_full = full_velocity(robot.model, base, v), full_acceleration(robot.model,
                                                                                 base, a)
        rate = pin.computeCentroidalMomentumTimeVariation(model, data, q_full, v_full, a_full)
        com, mass = data.com[0].copy(), data.mass[0]
        about_com = wrench[3:] + np.cross(base.pose[:3] - com, wrench[:3])
        expected = np.r_[rate.linear - mass * model.gravity.linear, rate.angular]
        scale = max(1.0, np.abs(expected).max())
        np.testing.assert_allclose(np.r_[wrench[:3], about_com], expected, atol=1e-10 * scale)


@pytest.mark.parametrize("path", ROBOTS, ids=lambda p: Path(p).stem)
def test_floating_inverse_equals_mujocos_mj_inverse(path, rng):
    """τ and the base wrench at a random floating state equal MuJoCo's qfrc_inverse."""
    import mujoco

    text = corpus_urdf(path).read_text()
    robot = load(str(corpus_urdf(path)), base="floating", friction=False)
    model = floating_model(text)
    n = len(robot.joints)
    base = BaseState(pose_from(np.r_[rng.normal(size=3), rng.uniform(-1, 1, 3)]),
                     rng.normal(size=6), rng.normal(size=6))
    q, v, a = rng.uniform(-0.5, 0.5, n), rng.normal(size=n), rng.normal(size=n)
    result = robot.inverse(q, v, a, base_pose=base.pose, base_twist=base.twist,
                           base_acc=base.acceleration)
    from robodyn.dynamics.base import full_acceleration, full_velocity

    q_full = robot.model.configuration(q, base.pose)
    data = state(model, robot.model, q_full, full_velocity(robot.model, base, v),
                 full_acceleration(robot.model, base, a))
    mujoco.mj_inverse(model, data)
    theirs = data.qfrc_inverse
    R = base.rotation
    expected_base = np.r_[theirs[0:3], R @ theirs[3:6]]  # MuJoCo: world force, local moment
    scale = max(1.0, np.abs(theirs).max())
    np.testing.assert_allclose(result.info["base"]["wrench"], expected_base, atol=1e-10 * scale)
    for joint, tau in zip(robot.joints, result["tau"], strict=True):
        assert tau == pytest.approx(theirs[model.joint(joint).dofadr[0]], abs=1e-10 * scale)


STANDING = [
    ("solo_description/robots/solo12.urdf", "solo_description/srdf/solo.srdf", "standing",
     ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"], "point"),
    ("talos_data/robots/talos_reduced.urdf", "talos_data/srdf/talos.srdf", "half_sitting",
     ["left_sole_link", "right_sole_link"], "6d"),
    ("anymal_b_simple_description/robots/anymal.urdf",
     "anymal_b_simple_description/srdf/anymal.srdf", "standing",
     ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"], "point"),
]


@pytest.mark.parametrize("path, srdf, stance, feet, kind", STANDING,
                         ids=lambda c: Path(c).stem if "/" in str(c) else None)
def test_standing_contact_forces_equal_mujocos_rigid_ones(path, srdf, stance, feet, kind):
    """Standing in its stance: robodyn's forces are MuJoCo's de-regularised equality forces,
    and robodyn's torques leave MuJoCo's robot at rest."""
    text = corpus_urdf(path).read_text()
    robot = load(str(corpus_urdf(path)), base="floating", friction=False)
    pose = read_stance(str(corpus_dir() / srdf), stance)
    q = [pose.joints.get(name, 0.0) for name in robot.joints]
    result = robot.gravity(q, base_pose=pose.base, contacts=[f"{f}:{kind}" for f in feet])
    links = [robot.model.model.frames[robot.model.frame_id(f)].name for f in feet]
    q_full = robot.model.configuration(np.array(q), pose.base)
    model = floating_model(text, links, [kind] * len(feet), q_full, robot.model)
    tau_full = robot.model.expand(result["tau"])
    data = state(model, robot.model, q_full, np.zeros(robot.model.model.nv), None, tau_full)
    theirs = contact_forces(model, data, links, [kind] * len(feet))
    weight = result.info["total_mass"] * G
    balance_ = data.qfrc_applied - data.qfrc_bias  # MuJoCo's robot at rest, our τ on it
    for link, ours, other in zip(links, result.info["contacts"], theirs, strict=True):
        mine = np.r_[ours["force"], ours.get("moment", [])]
        np.testing.assert_allclose(mine, other, atol=1e-9 * weight)
        balance_ += site_jacobian(model, data, f"c_{link}", kind).T @ mine
    np.testing.assert_allclose(balance_, 0.0, atol=1e-9 * weight)


def test_forward_with_contacts_holds_a_standing_robot_still():
    """Fed the standing torques, constrained forward dynamics gives no motion and the same
    contact forces."""
    path = "solo_description/robots/solo12.urdf"
    robot = load(str(corpus_urdf(path)), base="floating", friction=False)
    stance = read_stance(str(corpus_dir() / "solo_description/srdf/solo.srdf"), "standing")
    q = [stance.joints[name] for name in robot.joints]
    feet = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]
    standing = robot.gravity(q, base_pose=stance.base, contacts=feet)
    moving = robot.forward(q, tau=standing["tau"], base_pose=stance.base, contacts=feet)
    np.testing.assert_allclose(moving["qdd"], 0.0, atol=1e-9)
    np.testing.assert_allclose(moving.info["base"]["acceleration"], 0.0, atol=1e-9)
    for held, got in zip(standing.info["contacts"], moving.info["contacts"], strict=True):
        np.testing.assert_allclose(got["force"], held["force"], atol=1e-6)


def test_free_floating_forward_inverts_inverse(rng):
    """Without contacts, forward's base and joint accelerations give back the torques."""
    robot = load(str(corpus_urdf(ROBOTS[0])), base="floating", friction=False)
    n = len(robot.joints)
    q, v, tau = rng.uniform(-0.5, 0.5, n), rng.normal(size=n), rng.normal(size=n)
    twist = rng.normal(size=6)
    moving = robot.forward(q, v, tau, base_twist=twist)
    back = robot.inverse(q, v, moving["qdd"], base_twist=twist,
                         base_acc=moving.info["base"]["acceleration"])
    np.testing.assert_allclose(back["tau"], tau, atol=1e-9)
    np.testing.assert_allclose(back.info["base"]["wrench"], 0.0, atol=1e-9)


# ------------------------------------------------------------------ the corpus standing

LEGGED = [
    ("solo_description/robots/solo12.urdf", "solo_description/srdf/solo.srdf", "standing",
     ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"], "point"),
    ("go1_description/urdf/go1.urdf", "go1_description/srdf/go1.srdf", "standing",
     ["FL_foot", "FR_foot", "RL_foot", "RR_foot"], "point"),
    ("go2_description/urdf/go2.urdf", "go2_description/srdf/go2.srdf", "standing",
     ["FL_foot", "FR_foot", "RL_foot", "RR_foot"], "point"),
    ("a1_description/urdf/a1.urdf", "a1_description/srdf/a1.srdf", "standing",
     ["FL_foot", "FR_foot", "RL_foot", "RR_foot"], "point"),
    ("b1_description/urdf/b1.urdf", "b1_description/srdf/b1.srdf", "standing",
     ["FL_foot", "FR_foot", "RL_foot", "RR_foot"], "point"),
    ("anymal_b_simple_description/robots/anymal.urdf",
     "anymal_b_simple_description/srdf/anymal.srdf", "standing",
     ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"], "point"),
    ("anymal_c_simple_description/urdf/anymal.urdf",
     "anymal_c_simple_description/srdf/anymal.srdf", "standing",
     ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"], "point"),
    ("hyq_description/robots/hyq_no_sensors.urdf", "hyq_description/srdf/hyq.srdf",
     "standing", ["lf_foot", "rf_foot", "lh_foot", "rh_foot"], "point"),
    ("centauro_description/urdf/centauro.urdf", "centauro_description/srdf/centauro.srdf",
     "homing_nominal", ["contact_1", "contact_2", "contact_3", "contact_4"], "point"),
    ("talos_data/robots/talos_reduced.urdf", "talos_data/srdf/talos.srdf", "half_sitting",
     ["left_sole_link", "right_sole_link"], "6d"),
    ("talos_data/robots/talos_full_v2.urdf", "talos_data/srdf/talos.srdf", "half_sitting",
     ["left_sole_link", "right_sole_link"], "6d"),
    ("romeo_description/urdf/romeo_small.urdf", "romeo_description/srdf/romeo_small.srdf",
     "half_sitting", ["l_sole", "r_sole"], "6d"),
    ("icub_description/robots/icub_reduced.urdf", "icub_description/srdf/icub.srdf",
     "half_sitting", ["l_sole", "r_sole"], "6d"),
    ("simple_humanoid_description/urdf/simple_humanoid.urdf",
     "simple_humanoid_description/srdf/simple_humanoid.srdf", "half_sitting",
     ["l_ankle", "r_ankle"], "6d"),
    ("alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf",
     "alexander_description/srdf/alexander.srdf", "default", ["LEFT_FOOT", "RIGHT_FOOT"],
     "6d"),
]


@pytest.mark.parametrize("path, srdf, stance, feet, kind", LEGGED,
                         ids=lambda c: Path(c).stem if "/" in str(c) else None)
def test_legged_robots_in_their_stance_carry_exactly_their_weight(path, srdf, stance, feet,
                                                                  kind):
    """Through the CLI: the normal forces sum to m g (1e-9), the pose is held, and any
    torque beyond its effort limit is a warning."""
    args = ["gravity", str(corpus_urdf(path)), "--base", "floating", "--srdf",
            str(corpus_dir() / srdf), "--stance", stance, "--format", "json"]
    for foot in feet:
        args += ["--contact", f"{foot}:{kind}"]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    weight = data["total_mass"] * G
    total = sum(c["normal_force"] for c in data["contacts"])
    assert total == pytest.approx(weight, rel=1e-9)
    assert data["held"] is True
    assert set(data["base"]) >= {"frame", "wrench"} and len(data["base"]["wrench"]) == 6
    np.testing.assert_allclose(data["base"]["wrench"], 0.0, atol=1e-9 * weight)
    limits = {j: None for j in data["joints"]}
    over = [w for w in data["warnings"] if "above its effort limit" in w]
    assert all(any(j in w for j in limits) for w in over)
    if "simple_humanoid" in path:
        assert any("WAIST_P" in w for w in over)  # needs 42.1 N·m against 30


def test_a_point_footed_biped_cannot_stand():
    """bolt on two point feet: no forces balance a roll about the line through them."""
    result = load(str(corpus_urdf("bolt_description/robots/bolt.urdf")), base="floating")
    stance = read_stance(str(corpus_dir() / "bolt_description/srdf/bolt.srdf"), "standing")
    out = result.gravity([stance.joints.get(j, 0.0) for j in result.joints],
                         base_pose=stance.base, contacts=["FL_FOOT", "FR_FOOT"])
    assert out.info["held"] is False


def test_contacts_need_a_floating_base():
    """--contact on a fixed base is an input error with the way out."""
    from robodyn.errors import InputError

    with pytest.raises(InputError, match="add --base floating"):
        load("ir6").gravity(q=[0] * 6, contacts=["tool0"])


def test_balance_refuses_a_fixed_model():
    """The library's balance() says so too."""
    from robodyn.errors import InputError

    robot = load("ir6")
    with pytest.raises(InputError):
        balance(robot.model, robot.model.configuration(np.zeros(6)), np.zeros(6),
                [Contact("tool0")])


def test_a_urdf_with_its_own_floating_root_joint_uses_it(tmp_path):
    """world + a floating joint to the base: --base floating takes that joint as the base."""
    text = (DATA / "box4.urdf").read_text().replace(
        '<link name="body">', '<link name="world"/><joint name="free" type="floating">'
        '<parent link="world"/><child link="body"/></joint><link name="body">')
    urdf = tmp_path / "own.urdf"
    urdf.write_text(text)
    robot = load(str(urdf), base="floating")
    assert robot.model.base_frame == "body" and robot.model.model.nv == 6
    result = robot.gravity(q=[], contacts=FEET)
    np.testing.assert_allclose([c["normal_force"] for c in result.info["contacts"]],
                               [G] * 4, atol=1e-12)


def test_mujocos_state_of_a_wheeled_robot_sets_the_wheel_angles(rng):
    """tiago's wheels are continuous joints (Pinocchio stores cos θ, sin θ): the MuJoCo
    helper's state puts θ in qpos (it wrote cos θ), so the floating inverse of the mobile
    base agrees with mj_inverse to 1e-10 with the wheels turned."""
    import mujoco

    path = "tiago_description/robots/tiago.urdf"
    robot = load(str(corpus_urdf(path)), base="floating", friction=False)
    model = floating_model(corpus_urdf(path).read_text())
    n = len(robot.joints)
    q = rng.uniform(-0.5, 0.5, n)
    q[[robot.joints.index("wheel_left_joint"), robot.joints.index("wheel_right_joint")]] = 2.0
    base = BaseState(pose_from(np.r_[0.1, 0.2, 0.0, 0.1, -0.2, 0.3]), rng.normal(size=6),
                     rng.normal(size=6))
    v, a = rng.normal(size=n), rng.normal(size=n)
    from robodyn.dynamics.base import full_acceleration, full_velocity

    data = state(model, robot.model, robot.model.configuration(q, base.pose),
                 full_velocity(robot.model, base, v), full_acceleration(robot.model, base, a))
    assert data.qpos[model.joint("wheel_left_joint").qposadr[0]] == pytest.approx(2.0)
    mujoco.mj_inverse(model, data)
    result = robot.inverse(q, v, a, base_pose=base.pose, base_twist=base.twist,
                           base_acc=base.acceleration)
    theirs = data.qfrc_inverse
    scale = max(1.0, np.abs(theirs).max())
    for joint, tau in zip(robot.joints, result["tau"], strict=True):
        assert tau == pytest.approx(theirs[model.joint(joint).dofadr[0]], abs=1e-10 * scale)
