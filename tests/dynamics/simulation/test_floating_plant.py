"""Simulated floating robots: free fall against the parabola and MuJoCo, standing on contacts.

The bundled quadruped (robots/quadruped.urdf, 9.8 kg) stands with the trunk at 0.35 m,
hips at 0.6 rad and knees at −1.2 rad, its point feet on the ground. Free fall: the
centre of mass follows c(t) = c0 + ċ0 t + ½ g t² whatever the limbs do; MuJoCo's free
joint and mjINT_EULER are robodyn's floating state and "semi-implicit" step for step.
"""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.api import load
from robodyn.dynamics.base import rotation
from robodyn.errors import InputError

from mujoco_floating import contact_forces, floating_model, site_jacobian, state

FEET = ["FL_foot", "FR_foot", "HL_foot", "HR_foot"]
STANCE = [0.6, -1.2] * 4
STANCE_POSE = "0 0 0.35 0 0 0"
G = np.array([0.0, 0.0, -9.81])
TUMBLE = {"q0": [0.6, -1.2, 0.5, -1.0, 0.7, -1.3, 0.4, -0.9],
          "qd0": [1.0, -1.0, 0.5, 0.0, 0.0, 0.0, 2.0, 0.3],
          "base_pose": "0 0 1 0.2 -0.1 0.3", "base_twist": "0.1 0 1 1 2 0.5"}


def _quadruped(**kwargs):
    return load("quadruped", base="floating", **kwargs)


def _com(robot, run):
    """The centre of mass (N, 3) [m] and its velocity at the start [m/s]."""
    import pinocchio as pin

    model = robot.model
    com = np.array([pin.centerOfMass(model.model, model.data, model.configuration(q, b))
                    for q, b in zip(run.q, run.base, strict=True)])
    R = rotation(run.base[0])
    v = model.expand(run.qd[0])
    v[:3], v[3:6] = R.T @ run.base_twist[0, :3], R.T @ run.base_twist[0, 3:]
    pin.centerOfMass(model.model, model.data, model.configuration(run.q[0], run.base[0]), v)
    return com, np.array(model.data.vcom[0])


def test_a_tumbling_robot_in_free_fall_moves_its_com_on_a_parabola():
    """τ = 0, no contacts, thrown spinning with its legs swinging: c(t) = c0 + ċ0 t + ½ g t²
    to 1e-11 m over 0.5 s (RK4, 1 ms: 7e-13, ×1/16 per halved step), while the base
    turns and the joints move."""
    robot = _quadruped(friction=False)
    result = robot.simulate(**TUMBLE, duration=0.5)
    run = result.run
    com, velocity = _com(robot, run)
    t = run.t[:, None]
    expected = com[0] + velocity * t + 0.5 * G * t**2
    assert np.abs(com - expected).max() < 1e-11
    assert result.info["floating_base"]["rotation"] > 0.5
    assert np.abs(run.q[-1] - run.q[0]).max() > 0.1
    assert result.info["energy_drift"] < 1e-8


@pytest.mark.parametrize("integrator", ["semi-implicit", "rk4"])
def test_free_fall_matches_mujoco_step_for_step(integrator):
    """The tumbling fall against MuJoCo's free joint with the same step: semi-implicit is
    mjINT_EULER and RK4 is mjINT_RK4, both to 1e-9 (base pose and joints) over 0.5 s
    (RK4's stages combined in the chart at the step's start, as MuJoCo's are: 2e-15)."""
    mujoco = pytest.importorskip("mujoco")
    robot = _quadruped(friction=False)
    run = robot.simulate(**TUMBLE, duration=0.5, integrator=integrator).run
    model = floating_model(robot.model.description.text)
    model.opt.timestep = 1e-3
    model.opt.integrator = getattr(mujoco.mjtIntegrator,
                                   "mjINT_EULER" if integrator == "semi-implicit" else "mjINT_RK4")
    R = rotation(run.base[0])
    v = robot.model.expand(run.qd[0])
    v[:3], v[3:6] = R.T @ run.base_twist[0, :3], R.T @ run.base_twist[0, 3:]
    data = state(model, robot.model, robot.model.configuration(run.q[0], run.base[0]), v)
    addresses = [model.joint(name).qposadr[0] for name in robot.joints]
    base_error = joint_error = 0.0
    for k in range(len(run.t)):
        if k:
            mujoco.mj_step(model, data)
        pose = np.r_[data.qpos[:3], data.qpos[4:7], data.qpos[3]]
        pose[3:] *= np.sign(pose[6] * run.base[k, 6])  # q and −q are one rotation
        base_error = max(base_error, float(np.abs(pose - run.base[k]).max()))
        joint_error = max(joint_error, float(np.abs(data.qpos[addresses] - run.q[k]).max()))
    assert joint_error < 1e-9
    assert base_error < 1e-9
    assert np.abs(run.base[-1, :3] - run.base[0, :3]).max() > 0.5  # it did fall


def test_gravity_compensation_without_contacts_falls_rigidly():
    """--controller gravity with nothing to stand on: the joints hold (≤ 1e-9 rad) while
    the robot falls as one body, τ ≈ 0 (uniform gravity strains nothing)."""
    robot = _quadruped(friction=False)
    result = robot.simulate(q0=STANCE, base_pose=STANCE_POSE, controller="gravity",
                            duration=0.3, integrator="semi-implicit")
    run = result.run
    assert np.abs(run.q - run.q[0]).max() <= 1e-9
    assert np.abs(run.tau).max() < 1e-9
    assert run.base[-1, 2] < 0.35 - 0.4


def test_the_standing_quadruped_with_gravity_compensation_stands_still():
    """Default stance, four point feet, gravity compensation (friction on): over 1 s joints
    and base move ≤ 1e-9, the normal forces sum to m·g (1e-9 relative) in every row, and no
    foot pulls or slips."""
    result = _quadruped().simulate(q0=STANCE, base_pose=STANCE_POSE, contacts=FEET,
                                   controller="gravity", duration=1.0,
                                   integrator="semi-implicit")
    run = result.run
    assert np.abs(run.q - run.q[0]).max() <= 1e-9
    assert np.abs(run.base - run.base[0]).max() <= 1e-9
    forces = result.info["contact_forces"]
    weight = 9.8 * 9.81
    assert forces["weight"] == pytest.approx(weight, rel=1e-12)
    assert forces["normal_force_sum"] == pytest.approx([weight, weight], rel=1e-9)
    peaks = [c["peak_normal_force"] for c in forces["contacts"]]
    assert sum(peaks) == pytest.approx(weight, rel=1e-9)
    assert not any(c["pulled"] or c["slipped"] for c in forces["contacts"])
    assert run.forces.shape == (len(run.t), 12)
    assert not result.warnings


def test_the_standing_torques_and_forces_hold_mujocos_quadruped_too():
    """At t = 0 the run's contact forces are MuJoCo's (feet held by CONNECT equalities,
    forces de-regularised) to 1e-9 of the weight; MuJoCo's robot without the equalities,
    under the run's τ and those forces applied at its feet, stays within 1e-9 of the stance
    over 0.5 s (mjINT_EULER, 1 ms)."""
    mujoco = pytest.importorskip("mujoco")
    robot = _quadruped(friction=False)
    run = robot.simulate(q0=STANCE, base_pose=STANCE_POSE, contacts=FEET, controller="gravity",
                         duration=0.01, integrator="semi-implicit").run
    config = robot.model.configuration(run.q[0], run.base[0])
    model = floating_model(robot.model.description.text, FEET, ["point"] * 4, config,
                           robot.model)
    model.opt.timestep = 1e-3
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    zero = np.zeros(robot.model.model.nv)
    torques = robot.model.expand(run.tau[0])
    data = state(model, robot.model, config, zero, None, torques)
    theirs = np.concatenate(contact_forces(model, data, FEET, ["point"] * 4))
    weight = 9.8 * 9.81
    np.testing.assert_allclose(run.forces[0], theirs, atol=1e-9 * weight)
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    data = state(model, robot.model, config, zero, None, torques)
    feet = sum(site_jacobian(model, data, f"c_{foot}", "point").T @ run.forces[0, 3 * i:3 * i + 3]
               for i, foot in enumerate(FEET))
    data.qfrc_applied[:] += feet
    start = data.qpos.copy()
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert np.abs(data.qpos - start).max() < 1e-9


def test_without_torque_the_quadruped_collapses():
    """--controller none on the same feet: the knees fold (> 0.1 rad in 0.3 s) and the
    trunk sinks, the feet held where they were (RK4: drift < 1e-6 m without Baumgarte
    stabilisation)."""
    result = _quadruped().simulate(q0=STANCE, base_pose=STANCE_POSE, contacts=FEET,
                                   duration=0.3)
    run = result.run
    knees = [robot_joint.endswith("knee") for robot_joint in run.joints]
    assert np.abs(run.q[-1, knees] - run.q[0, knees]).min() > 0.1
    assert run.base[-1, 2] < 0.35 - 0.02
    assert max(c["drift"] for c in result.info["contact_forces"]["contacts"]) < 1e-6


@pytest.mark.parametrize("controller, gains", [("pd-gravity", {"kp": 50.0}),
                                               ("computed-torque", {"kp": 400.0})])
def test_feedback_laws_on_contacts_hold_the_stance(controller, gains):
    """pd-gravity and computed-torque aimed at the stance it starts in hold it (≤ 1e-9)."""
    result = _quadruped(friction=False).simulate(
        q0=STANCE, base_pose=STANCE_POSE, contacts=FEET, controller=controller,
        target=STANCE, duration=0.2, integrator="semi-implicit", **gains)
    run = result.run
    assert np.abs(run.q - run.q[0]).max() <= 1e-9
    assert np.abs(run.base - run.base[0]).max() <= 1e-9


def test_computed_torque_of_a_floating_base_without_contacts_is_refused():
    """Nothing actuates the base: a one-line input error saying so."""
    with pytest.raises(InputError, match="without contacts is underactuated"):
        _quadruped().simulate(q0=STANCE, controller="computed-torque", target=STANCE,
                              kp=100.0, duration=0.1)


def test_contacts_need_a_floating_base():
    """--contact on a fixed base is refused, as by the other commands."""
    with pytest.raises(InputError, match="--contact needs a floating base"):
        load("quadruped").simulate(q0=STANCE, contacts=FEET, duration=0.1)


def test_the_run_columns_carry_the_base_and_the_contact_forces():
    """base_x … base_qw (a unit quaternion) and f_<frame>_x/_y/_z in world axes, the rows'
    own forces; a 6d contact adds m_<frame>_x/_y/_z."""
    run = _quadruped().simulate(q0=STANCE, base_pose=STANCE_POSE, duration=0.01,
                                contacts=["FL_foot:6d", *FEET[1:]], controller="gravity").run
    columns = run.columns()
    names = list(columns)
    assert names[names.index("base_x"):names.index("base_qw") + 1] == [
        "base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"]
    quaternion = np.stack([columns[f"base_q{a}"] for a in "xyzw"], axis=1)
    np.testing.assert_allclose(np.linalg.norm(quaternion, axis=1), 1.0, atol=1e-12)
    assert [n for n in names if n.startswith(("f_", "m_"))] == [
        "f_FL_foot_x", "f_FL_foot_y", "f_FL_foot_z", "m_FL_foot_x", "m_FL_foot_y",
        "m_FL_foot_z", *[f"f_{foot}_{a}" for foot in FEET[1:] for a in "xyz"]]
    np.testing.assert_array_equal(columns["f_HR_foot_z"], run.forces[:, -1])
    assert names[-3:] == ["kinetic_energy", "potential_energy", "total_energy"]
