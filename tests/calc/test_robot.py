"""calc/robot.py: `Robot`'s calculations against closed forms (the pendulum, the two-link
arm with point masses at its tips), against each other (forward inverts inverse, the
terms sum to τ) and against the weight of a floating quadruped; the columns, notes,
warnings and input records each method adds, and its refusals."""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

import robodyn
from robodyn.calc.robot import WRENCH_CONVENTION, Robot, _finished
from robodyn.errors import InputError, ModelError, OptionError
from robodyn.results import Result, column
from robodyn.values import units

from support import sample

G = 9.81
# the pendulum sample: bob mass [kg], arm [m], inertia about the pivot [kg·m²], damping,
# Coulomb friction, effort limit
MB, LB, IB, DAMP, COULOMB, PIVOT_LIMIT = 1.0, 0.5, 0.001 + 1.0 * 0.5**2, 0.05, 0.1, 10.0
# the two-link arm sample: tip masses [kg], lengths [m], their own inertias [kg·m²]
M1, M2, L1, L2, I1, I2 = 1.0, 0.5, 1.0, 0.8, 0.001, 0.0005


def _arm(q: np.ndarray, qd: np.ndarray):  # type: ignore[no-untyped-def]
    """The two-link arm's M(q), C(q, q̇) q̇ and g(q), angles from the horizontal."""
    c1, c2, s2 = np.cos(q[0]), np.cos(q[1]), np.sin(q[1])
    c12 = np.cos(q[0] + q[1])
    m11 = M1 * L1**2 + I1 + M2 * (L1**2 + L2**2 + 2 * L1 * L2 * c2) + I2
    m12 = M2 * (L2**2 + L1 * L2 * c2) + I2
    mass = np.array([[m11, m12], [m12, M2 * L2**2 + I2]])
    h = M2 * L1 * L2 * s2
    coriolis = np.array([-h * (2 * qd[0] * qd[1] + qd[1] ** 2), h * qd[0] ** 2])
    gravity = G * np.array([(M1 + M2) * L1 * c1 + M2 * L2 * c12, M2 * L2 * c12])
    return mass, coriolis, gravity


def _tip_jacobian_transpose_z(q: np.ndarray) -> np.ndarray:
    """Jᵀ e_z of the arm's tip: the torques a unit upward force at the tip takes [m]."""
    return np.array([L1 * np.cos(q[0]) + L2 * np.cos(q[0] + q[1]), L2 * np.cos(q[0] + q[1])])


@pytest.fixture(scope="module")
def arm() -> Robot:
    """The two-link arm, no payload (it has no <dynamics>: no friction)."""
    return robodyn.load("two_link_arm")


@pytest.fixture(scope="module")
def pendulum() -> Robot:
    """The pendulum with its damping and Coulomb friction."""
    return robodyn.load("pendulum")


Q, QD, QDD = np.array([0.3, 0.4]), np.array([1.2, -0.7]), np.array([0.5, 2.0])


def test_inverse_is_the_closed_form_term_by_term(arm):
    """τ = M q̈ + C q̇ + g of the textbook arm; each term column is its closed form, and
    they sum to τ."""
    mass, coriolis, gravity = _arm(Q, QD)
    result = arm.inverse(Q, QD, QDD, terms=True)
    np.testing.assert_allclose(result["tau"], mass @ QDD + coriolis + gravity, rtol=1e-12)
    np.testing.assert_allclose(result["inertial"], mass @ QDD, rtol=1e-12)
    np.testing.assert_allclose(result["coriolis"], coriolis, rtol=1e-12)
    np.testing.assert_allclose(result["gravity"], gravity, rtol=1e-12)
    np.testing.assert_array_equal(result["external"], [0.0, 0.0])
    np.testing.assert_array_equal(result["friction"], [0.0, 0.0])
    total = sum(result[k] for k in ("inertial", "coriolis", "gravity", "external",
                                    "friction"))
    np.testing.assert_allclose(total, result["tau"], rtol=1e-13, atol=1e-13)
    assert result.units["tau"] == ["N*m", "N*m"]


def test_inverse_matrices_are_m_and_c(arm):
    """matrices=True adds M(q) (the closed form, symmetric) and C(q, q̇) with C q̇ the
    Coriolis term."""
    mass, coriolis, _ = _arm(Q, QD)
    result = arm.inverse(Q, QD, QDD, matrices=True)
    np.testing.assert_allclose(result["mass_matrix"], mass, rtol=1e-12)
    np.testing.assert_allclose(result["coriolis_matrix"] @ QD, coriolis, rtol=1e-12)


def test_inverse_with_a_wrench_adds_jt_f(arm):
    """A force the robot exerts at its tip adds Jᵀ F to τ: an upward 5 N push at the tip
    (world-aligned) needs 5·(l1 c1 + l2 c12, l2 c12) more; the info names the convention."""
    plain = arm.inverse(Q, QD, QDD)
    pushed = arm.inverse(Q, QD, QDD, frame="tip", force="0 0 5", terms=True)
    np.testing.assert_allclose(pushed["tau"] - plain["tau"], 5 * _tip_jacobian_transpose_z(Q),
                               rtol=1e-12)
    np.testing.assert_allclose(pushed["external"], 5 * _tip_jacobian_transpose_z(Q),
                               rtol=1e-12)
    assert pushed.info["wrench"] == {"frame": "tip", "reference": "local-world-aligned",
                                     "convention": WRENCH_CONVENTION}
    assert pushed.inputs["wrench"]["force"] == [0.0, 0.0, 5.0]


def test_inverse_of_the_pendulum_with_friction(pendulum):
    """τ = I q̈ + m g l sin q + b q̇ + f sign(q̇) for the pendulum (friction on)."""
    q, qd, qdd = 0.4, -0.8, 1.5
    result = pendulum.inverse([q], [qd], [qdd], terms=True)
    expected = IB * qdd + MB * G * LB * np.sin(q) + DAMP * qd + COULOMB * np.sign(qd)
    np.testing.assert_allclose(result["tau"], [expected], rtol=1e-12)
    np.testing.assert_allclose(result["friction"], [DAMP * qd - COULOMB], rtol=1e-12)


def test_inverse_measured_gives_the_residual(pendulum):
    """A measured τ is shown beside the model's, with τ_meas − τ."""
    result = pendulum.inverse([0.4], measured=[2.5])
    tau = MB * G * LB * np.sin(0.4)
    np.testing.assert_allclose(result["tau_measured"], [2.5])
    np.testing.assert_allclose(result["residual"], [2.5 - tau], rtol=1e-9)


@pytest.mark.parametrize("measured", [{"elbow": 2.0}, "elbow=2"])
def test_joints_a_measurement_does_not_name_are_not_measured(arm, measured):
    """A measured map (or name=value text) naming one joint leaves the others unmeasured:
    no τ_meas and no residual there (NaN: "—" in tables, null in JSON), not a residual
    against a fabricated 0; the named joint's residual is 2 − g(q) of the closed form."""
    from robodyn.render.json import result_data

    result = arm.inverse(Q, measured=measured)
    gravity = _arm(Q, np.zeros(2))[2]
    assert result["tau_measured"][1] == 2.0
    assert result["residual"][1] == pytest.approx(2.0 - gravity[1], rel=1e-9)
    assert np.isnan(result["tau_measured"][0]) and np.isnan(result["residual"][0])
    data = result_data(result)
    assert data["tau_measured"] == [None, 2.0] and data["residual"][0] is None  # type: ignore[index]


def test_a_measurement_with_a_nan_is_still_refused(pendulum):
    """NaN given as a value (not left out) is a bad input, as before."""
    with pytest.raises(InputError, match="finite"):
        pendulum.inverse([0.4], measured=[float("nan")])


def test_forward_inverts_inverse(arm, pendulum):
    """forward(q, q̇, inverse(q, q̇, q̈).τ) gives q̈ back, friction included."""
    tau = arm.inverse(Q, QD, QDD)["tau"]
    np.testing.assert_allclose(arm.forward(Q, QD, tau)["qdd"], QDD, rtol=1e-10)
    tau = pendulum.inverse([0.4], [-0.8], [1.5])["tau"]
    back = pendulum.forward([0.4], [-0.8], tau)
    np.testing.assert_allclose(back["qdd"], [1.5], rtol=1e-10)
    assert back.units["qdd"] == ["rad/s^2"]
    assert any("sign(q̇)" in note for note in back.notes)  # friction on: said


def test_forward_of_a_falling_pendulum(pendulum):
    """τ = 0: q̈ = −(m g l sin q + b q̇ + f sign q̇) / I."""
    result = pendulum.forward([0.3], [1.0], [0.0])
    expected = -(MB * G * LB * np.sin(0.3) + DAMP + COULOMB) / IB
    np.testing.assert_allclose(result["qdd"], [expected], rtol=1e-12)


def test_gravity_is_m_g_l_sin_q_with_its_limit_ratio(pendulum):
    """g(q) = m g l sin q; the limit column is the URDF effort and the ratio |τ|/limit."""
    q = np.array([-0.9])
    result = pendulum.gravity(q)
    tau = MB * G * LB * np.sin(q)
    np.testing.assert_allclose(result["tau"], tau, rtol=1e-12)
    np.testing.assert_array_equal(result["effort_limit"], [PIVOT_LIMIT])
    np.testing.assert_allclose(result["effort_ratio"], np.abs(tau) / PIVOT_LIMIT, rtol=1e-12)
    assert result.command == "gravity" and result.warnings == []


def test_gravity_with_a_payload_splits_its_share():
    """A 2 kg payload at the tip: τ with it, τ without it (the bare arm's g) and their
    difference 2 g (l1 c1 + l2 c12, l2 c12)."""
    robot = robodyn.load("two_link_arm", payload="2 kg", payload_frame="tip")
    result = robot.gravity(Q)
    bare = _arm(Q, QD)[2]
    delta = 2.0 * G * _tip_jacobian_transpose_z(Q)
    np.testing.assert_allclose(result["tau_without_payload"], bare, rtol=1e-12)
    np.testing.assert_allclose(result["payload_delta"], delta, rtol=1e-12)
    np.testing.assert_allclose(result["tau"], bare + delta, rtol=1e-12)
    assert result.inputs["payload"] == {"mass": 2.0, "frame": "tip", "com": [0.0, 0.0, 0.0],
                                        "inertia": [[0.0] * 3] * 3}


def test_unloaded_is_the_robot_without_its_payload():
    """`unloaded` weighs the payload less and keeps the gravity; its g is the bare arm's."""
    robot = robodyn.load("two_link_arm", payload="2 kg", payload_frame="tip",
                         gravity="0 0 -3")
    loaded, bare = robot.model.model, robot.unloaded.model
    assert pin.computeTotalMass(loaded) - pin.computeTotalMass(bare) == pytest.approx(2.0)
    np.testing.assert_array_equal(bare.gravity.linear, [0.0, 0.0, -3.0])
    g = pin.computeGeneralizedGravity(bare, robot.unloaded.data, Q)
    np.testing.assert_allclose(g, _arm(Q, QD)[2] * 3.0 / G, rtol=1e-12)


def test_gravity_beyond_the_effort_limit_is_warned_of(tmp_path):
    """A 2 kg payload at the bob: 3 kg at 0.5 m, horizontal, needs 14.7 N·m, above the
    pivot's 10 N·m: a warning with both numbers."""
    robot = robodyn.load("pendulum", payload="2 kg", payload_frame="bob",
                         payload_com="0 0 -0.5")
    result = robot.gravity("90 deg")
    tau = 3.0 * G * LB
    np.testing.assert_allclose(result["tau"], [tau], rtol=1e-12)
    assert result.warnings == [f"joint 'pivot' needs |τ| = {tau:.4g} N·m, above its effort "
                               "limit 10 N·m"]
    np.testing.assert_allclose(result["effort_ratio"], [tau / PIVOT_LIMIT], rtol=1e-12)


def test_gravity_adds_a_rotor_files_offset_unless_friction_is_off(tmp_path):
    """A side file's constant offset is added to the holding torque; --no-friction drops
    it."""
    rotors = tmp_path / "rotors.toml"
    rotors.write_text("[pivot]\noffset = -0.05\n")
    tau = MB * G * LB * np.sin(0.7)
    with_offset = robodyn.load("pendulum", rotors=str(rotors)).gravity([0.7])
    np.testing.assert_allclose(with_offset["tau"], [tau - 0.05], rtol=1e-12)
    without = robodyn.load("pendulum", rotors=str(rotors), friction=False).gravity([0.7])
    np.testing.assert_allclose(without["tau"], [tau], rtol=1e-12)


def test_gravity_without_q_is_refused(pendulum):
    """No q, no state, no SRDF: an OptionError naming --q."""
    with pytest.raises(OptionError, match="--q is required"):
        pendulum.gravity()


def test_wrench_is_jt_f(arm):
    """wrench: τ = Jᵀ F alone (no gravity) for an upward 5 N force at the tip."""
    result = arm.wrench(Q, "tip", force="0 0 5")
    np.testing.assert_allclose(result["tau"], 5 * _tip_jacobian_transpose_z(Q), rtol=1e-12)
    assert result.keys() == ["tau"] and result.command == "wrench"


def test_wrench_with_a_payload_carries_its_weight():
    """With a payload, τ = Jᵀ F + the payload's weight; both parts are columns."""
    robot = robodyn.load("two_link_arm", payload="1 kg", payload_frame="tip")
    result = robot.wrench(Q, "tip", force="0 0 5")
    np.testing.assert_allclose(result["wrench_torque"], 5 * _tip_jacobian_transpose_z(Q),
                               rtol=1e-12)
    np.testing.assert_allclose(result["payload_torque"], G * _tip_jacobian_transpose_z(Q),
                               rtol=1e-12)
    np.testing.assert_allclose(result["tau"], (5 + G) * _tip_jacobian_transpose_z(Q),
                               rtol=1e-12)


def test_wrench_needs_a_force_or_a_moment(arm):
    """wrench without force and moment is refused; so is a frame given alone anywhere."""
    with pytest.raises(InputError, match="wrench needs a force and/or a moment"):
        arm.wrench(Q)
    with pytest.raises(InputError, match="--frame 'tip' needs a force and/or a moment"):
        arm.gravity(Q, frame="tip")
    assert arm.make_wrench() is None


def test_values_convert_by_each_joints_kind():
    """values(): a revolute joint's q in rad, the prismatic quill's in m, absent ones 0."""
    scara = robodyn.load("scara")
    values = scara.values({"quill": "10 cm", "j1": "90 deg"}, "q")
    np.testing.assert_allclose(values, [np.pi / 2, 0.0, 0.1, 0.0], rtol=1e-15)
    with pytest.raises(InputError, match=r"--q of joint 'quill'.*is not a length"):
        scara.values({"quill": "1 deg"}, "q", "--q")


def test_inputs_record_the_state_in_si_and_is_json(tmp_path):
    """The inputs record: robot, each state vector in SI with its units (m for the
    prismatic joint), gravity, payload, friction, versions; JSON-ready."""
    scara = robodyn.load("scara", gravity="0 0 -9")
    result = scara.inverse("0, 0, 20 mm, 0", qd="0 0 0.1 0")
    record = json.loads(json.dumps(result.inputs))
    assert record["robot"] == "scara"
    assert record["q"] == pytest.approx([0.0, 0.0, 0.02, 0.0])
    assert record["units"]["q"] == ["rad", "rad", "m", "rad"]
    assert record["units"]["qd"] == ["rad/s", "rad/s", "m/s", "rad/s"]
    assert record["gravity"] == [0.0, 0.0, -9.0]
    assert record["payload"] is None and record["friction"] is True
    assert record["versions"]["pinocchio"] == pin.__version__
    path = str(sample("pendulum"))
    assert robodyn.load(path).inputs()["robot"] == path


# a tree whose file order (j1, j2, j3) is not Pinocchio's depth-first one (j1, j3, j2)
_BRANCHED = """<robot name="branched">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.3 0 0"/><mass value="2"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="c"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="100" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="base"/><child link="b"/>
    <axis xyz="0 -1 0"/></joint>
  <joint name="j3" type="revolute"><parent link="a"/><child link="c"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="1"/></joint>
</robot>
"""


@pytest.fixture
def branched(tmp_path) -> Robot:
    path = tmp_path / "branched.urdf"
    path.write_text(_BRANCHED)
    return robodyn.load(str(path))


def test_positional_values_in_file_order_are_noted_where_pinocchio_differs(branched):
    """Positional values follow the file's joint order even where Pinocchio's differs
    (they reach the joints a map names), and a note says so; named values need none."""
    assert branched.joints == ["j1", "j2", "j3"] and branched.order_differs
    q = [0.2, -0.5, 0.9]
    positional = branched.gravity(q)
    named = branched.gravity({"j1": 0.2, "j2": -0.5, "j3": 0.9})
    np.testing.assert_allclose(positional["tau"], named["tau"], rtol=1e-15)
    # j2 carries b alone: 2 kg at 0.3 m; j3 carries c: 1 kg at 0.2 m
    np.testing.assert_allclose(named["tau"][1:], [2 * G * 0.3 * np.cos(-0.5),
                                                  G * 0.2 * np.cos(0.2 + 0.9)], rtol=1e-12)
    assert any("positional values are in the URDF file's joint order" in n
               for n in positional.notes)
    assert not any("joint order" in n for n in named.notes)


def test_a_joint_without_an_effort_limit_has_no_ratio(branched):
    """The continuous joint j2 has no <limit>: its limit and ratio are NaN (null in JSON),
    which is not an error, and no warning is made for it."""
    result = branched.gravity([0.0, 0.0, 0.0])
    assert np.isnan(result["effort_limit"][1]) and np.isnan(result["effort_ratio"][1])
    assert result["effort_limit"][0] == 100.0
    assert result.warnings == []


def test_a_non_finite_result_is_a_model_error(pendulum):
    """_finished refuses a column that is not finite, naming the file and the column,
    but lets NaN stand in the effort-limit columns."""
    tau = column("tau", "τ", np.array([np.inf]), [units.TORQUE])
    message = f"{pendulum.model.description.path}: tau is not finite"
    with pytest.raises(ModelError, match=re.escape(message)):
        _finished(Result("gravity", "pendulum", ["pivot"], [tau]), pendulum.model)
    limit = column("effort_limit", "limit", np.array([np.nan]), [units.TORQUE])
    ok = Result("gravity", "pendulum", ["pivot"],
                [column("tau", "τ", np.array([1.0]), [units.TORQUE]), limit])
    assert _finished(ok, pendulum.model) is ok


POSE = np.array([0.1, 0.2, 0.3])  # the floating quadruped's base position [m], yawed 0.5 rad
YAW = 0.5


@pytest.fixture(scope="module")
def floating():  # type: ignore[no-untyped-def]
    """The floating quadruped held by its base alone, at the origin and at POSE, yawed."""
    robot = robodyn.load("quadruped", base="floating")
    q = [0.5, -1.0] * 4
    return robot, robot.gravity(q), robot.gravity(q, base_pose=f"{' '.join(map(str, POSE))} 0 0 "
                                                              f"{YAW}")


def test_a_floating_base_carries_the_whole_weight(floating):
    """Without contacts the base needs the robot's weight (its URDF masses summed, times
    g) upward and the moment (c − p) × F about its origin."""
    robot, _, moved = floating
    masses = [float(m.get("value")) for m in ET.parse(robot.model.description.path)
              .getroot().iter("mass")]
    assert moved.info["total_mass"] == pytest.approx(sum(masses), rel=1e-12)
    force = np.array([0.0, 0.0, sum(masses) * G])
    wrench = np.array(moved.info["base"]["wrench"])
    np.testing.assert_allclose(wrench[:3], force, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(wrench[3:], np.cross(np.array(moved.info["com"]) - POSE, force),
                               rtol=1e-9, atol=1e-9)
    assert moved.info["base"]["axes"] == "world"


def test_a_floating_robots_com_moves_with_its_base(floating):
    """The CoM at the moved base is the base position plus the yawed CoM at the origin, and
    the joint torques do not change with the base's pose about the vertical."""
    _, home, moved = floating
    c, s = np.cos(YAW), np.sin(YAW)
    yaw = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(moved.info["com"], POSE + yaw @ np.array(home.info["com"]),
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(moved["tau"], home["tau"], rtol=1e-10, atol=1e-12)


def test_a_floating_robots_inputs_name_its_base(floating):
    """The inputs record the base's pose (a quaternion of the yaw), at rest."""
    robot, _, moved = floating
    quaternion = [0.0, 0.0, np.sin(YAW / 2), np.cos(YAW / 2)]
    assert moved.inputs["base"]["type"] == "floating"
    assert moved.inputs["base"]["frame"] == robot.model.base_frame
    assert moved.inputs["base"]["pose"] == pytest.approx([*POSE, *quaternion], abs=1e-15)
    assert moved.inputs["base"]["twist"] == moved.inputs["base"]["acceleration"] == [0.0] * 6


def test_a_floating_robots_wrench_is_jt_f_at_its_base_pose():
    """wrench of a floating robot (its base held at --base-pose): τ = Jᵀ F over the joints'
    columns of Pinocchio's own free-flyer Jacobian of the raw URDF, world-aligned (it was
    an AssertionError), and the inputs name the base."""
    robot = robodyn.load("quadruped", base="floating")
    q = np.array([0.5, -1.0, 0.3, -0.7, -0.2, -1.1, 0.4, -0.9])
    pose = [*POSE, 0.3, -0.2, YAW]
    force, moment = np.array([1.0, -2.0, 5.0]), np.array([0.3, 0.1, -0.4])
    result = robot.wrench(q, "FL_foot", force=force, moment=moment, base_pose=pose)
    model = pin.buildModelFromXML(robot.model.description.text, pin.JointModelFreeFlyer())
    data = model.createData()
    rotation = pin.rpy.rpyToMatrix(*pose[3:])
    configuration = pin.neutral(model)
    configuration[:7] = pin.SE3ToXYZQUAT(pin.SE3(rotation, np.array(POSE)))
    for name, value in zip(robot.joints, q, strict=True):
        configuration[model.joints[model.getJointId(name)].idx_q] = value
    jacobian = pin.computeFrameJacobian(model, data, configuration,
                                        model.getFrameId("FL_foot"), pin.LOCAL_WORLD_ALIGNED)
    columns = [model.joints[model.getJointId(name)].idx_v for name in robot.joints]
    expected = jacobian[:, columns].T @ np.r_[force, moment]
    np.testing.assert_allclose(result["tau"], expected, rtol=1e-12, atol=1e-12)
    assert result.inputs["base"]["type"] == "floating"
    assert robot.wrench(q, "FL_foot", force=force)["tau"] == pytest.approx(
        pin.computeFrameJacobian(model, data, np.r_[0, 0, 0, 0, 0, 0, 1, configuration[7:]],
                                 model.getFrameId("FL_foot"), pin.LOCAL_WORLD_ALIGNED)
        [:3, columns].T @ force, abs=1e-12)  # no pose: the base at the origin, unrotated


def test_a_mimic_joint_named_in_a_vector_is_said_to_follow_its_driver():
    """A mimic joint takes no value of its own: naming it (text or a map) says whom it
    follows and how (slide = 0.01·q_j1·0.5 … through j2, resolved to j1), not that no
    joint of that name exists."""
    from support import DATA

    robot = robodyn.load(str(DATA / "mimic_chain.urdf"))
    for value in ("slide=0.1", {"slide": 0.1}):
        with pytest.raises(InputError) as raised:
            robot.gravity(q=value)
        message = str(raised.value)
        assert "no joint named" not in message
        assert "'slide' is a mimic joint" in message and "follows 'j1'" in message
        assert "q = 0.005·q_j1 + 0.003" in message and "give j1" in message
    with pytest.raises(InputError, match=r"'twist' is a mimic joint.*follows 'spin'"):
        robot.inverse(q="j1=0.2", qd="twist=1")
    with pytest.raises(InputError, match="no joint named 'elbow'"):
        robot.gravity(q="elbow=0.1")  # a name that is nowhere stays "no joint named"


def test_notes_are_the_descriptions_and_the_models():
    """`notes` joins what loading the URDF and building the model said: the fixed
    quadruped is told it looks legged."""
    fixed = robodyn.load("quadruped")
    assert fixed.notes == list(fixed.model.description.notes) + fixed.model.notes
    assert any("looks legged" in note for note in fixed.notes)


def test_wrench_on_a_floating_robot_gives_the_base_its_share(floating):
    """A floating quadruped pressing its front-left foot down with 10 N (F = (0, 0, −10),
    world axes at the foot): the joints take J_jointsᵀ F and the base the rest, J_baseᵀ F
    in world axes — the ground pushes the foot up, so the base must be held down by 10 N
    with the moment (p_foot − p_base) × (0, 0, −10) — from Pinocchio's free-flyer
    Jacobian directly; on the other three feet, their forces carry that share instead
    (the base needs nothing) and sum to the 10 N down. It raised an AssertionError (no
    base state)."""
    robot = floating[0]
    q = [0.5, -1.0] * 4
    pose = f"{' '.join(map(str, POSE))} 0 0 {YAW}"
    result = robot.wrench(q, "FL_foot", force="0 0 -10", base_pose=pose)
    model = robot.model.model
    data = model.createData()
    q_full = robot.model.configuration(np.array(q), np.r_[POSE, 0, 0, np.sin(YAW / 2),
                                                          np.cos(YAW / 2)])
    J = pin.computeFrameJacobian(model, data, q_full, model.getFrameId("FL_foot"),
                                 pin.LOCAL_WORLD_ALIGNED)[:3]
    generalized = J.T @ np.array([0.0, 0.0, -10.0])
    index = [robot.model.joints[i].idx_v for i in range(len(robot.joints))]
    np.testing.assert_allclose(result["tau"], generalized[index], atol=1e-12)
    R = data.oMi[1].rotation
    foot = data.oMf[model.getFrameId("FL_foot")].translation
    wrench = np.array(result.info["base"]["wrench"])
    np.testing.assert_allclose(wrench, np.r_[R @ generalized[:3], R @ generalized[3:6]],
                               atol=1e-12)
    np.testing.assert_allclose(wrench, np.r_[0, 0, -10, np.cross(foot - POSE, [0, 0, -10])],
                               atol=1e-12)
    standing = robot.wrench(q, "FL_foot", force="0 0 -10", base_pose=pose,
                            contacts=["FR_foot", "HL_foot", "HR_foot"])
    np.testing.assert_allclose(standing.info["base"]["wrench"], 0.0, atol=1e-12)
    forces = np.array([c["force"] for c in standing.info["contacts"]])
    np.testing.assert_allclose(forces.sum(axis=0), [0, 0, -10], atol=1e-9)
    assert standing.inputs["contacts"] == ["FR_foot:point", "HL_foot:point", "HR_foot:point"]


@pytest.mark.parametrize(("mu", "message"), [
    (-1.0, "--friction-coefficient: -1 is negative"),
    (float("nan"), "--friction-coefficient: nan is not a finite number"),
    ("slippery", "--friction-coefficient: 'slippery' is not a number"),
])
def test_friction_coefficient_is_checked_as_the_command_lines(mu, message):
    """μ of the API is refused as --friction-coefficient is (negative, NaN, a word), by
    gravity, inverse, a run and a simulation, before any dynamics: never a NaN judged in
    scipy's linprog (its ValueError) or a str compared with floats (TypeError)."""
    robot = robodyn.load("quadruped", base="floating")
    feet = ["FL_foot", "FR_foot", "HL_foot", "HR_foot"]
    q = {"FL_knee": -1.2}
    calls = [lambda: robot.gravity(q=q, base_pose="0 0 0.35 0 0 0", contacts=feet,
                                   friction_coefficient=mu),
             lambda: robot.inverse(q=q, base_pose="0 0 0.35 0 0 0", contacts=feet,
                                   friction_coefficient=mu),
             lambda: robot.simulate(q0=np.zeros(len(robot.joints)), duration=0.01,
                                    contacts=feet, friction_coefficient=mu),
             lambda: robot.inverse_trajectory("no-such-run.csv", friction_coefficient=mu)]
    for call in calls:
        with pytest.raises(InputError, match=f"^{re.escape(message)}"):
            call()
    assert robot.gravity(q=q, base_pose="0 0 0.35 0 0 0", contacts=feet,
                         friction_coefficient="0.8").info["friction_coefficient"] == 0.8
