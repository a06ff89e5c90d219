"""Building models: joints as users count them, mimic joints, payloads, refusals."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.description.end_effector import end_effector
from robodyn.description.load import load_description
from robodyn.errors import InputError, ModelError
from robodyn.model import Payload, build_model

from support import corpus_urdf, sample


def _variant(tmp_path, name, old, new):
    """A copy of a sample robot with one piece of text replaced."""
    path = tmp_path / f"{name}-variant.urdf"
    text = sample(name).read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    return load_description(str(path))


def test_continuous_joint_counts_once_though_pinocchio_stores_two():
    """ir6's continuous wrist_3 is one user joint, two configuration entries."""
    robot = build_model(load_description("ir6"))
    assert robot.names[-1] == "wrist_3" and len(robot.joints) == 6
    assert robot.model.nq == 7 and robot.model.nv == 6
    assert robot.joints[-1].nq == 2 and robot.joints[-1].lower is None


def test_mimic_joint_is_driven_not_counted():
    """panda's second finger mimics the first: 8 user joints, not 9."""
    path = corpus_urdf("panda_description/urdf/panda.urdf")
    robot = build_model(load_description(str(path)))
    assert "panda_finger_joint2" not in robot.names and len(robot.joints) == 8
    assert robot.notes == []


def test_mimic_joints_pinocchio_cannot_couple_are_coupled_by_robodyn():
    """romeo's mimic joints defeat Pinocchio's parser; robodyn couples them through G."""
    path = corpus_urdf("romeo_description/urdf/romeo.urdf")
    robot = build_model(load_description(str(path)))
    mimics = [j.name for j in robot.description.joints if j.mimic is not None]
    assert mimics and not set(mimics) & set(robot.names)
    assert {m.name for m in robot.mimics} == set(mimics)
    for mimic in robot.mimics:
        urdf = robot.description.joint(mimic.name).mimic
        assert robot.coupling[mimic.idx_v, mimic.driver] == pytest.approx(urdf.multiplier)


def test_floating_joint_is_refused_clearly(tmp_path):
    """A floating joint gives a ModelError naming file, line and joint."""
    description = _variant(tmp_path, "pendulum", 'type="revolute"', 'type="floating"')
    with pytest.raises(ModelError, match=r"pendulum-variant\.urdf:\d+: joint 'pivot' is "
                                         "floating"):
        build_model(description)


def test_robot_without_moving_joint_is_refused(tmp_path):
    """A robot whose joints are all fixed has nothing to compute."""
    description = _variant(tmp_path, "pendulum", 'type="revolute"', 'type="fixed"')
    with pytest.raises(ModelError, match="has no moving joint"):
        build_model(description)


def test_robot_without_moving_joint_is_pointed_to_a_floating_base(tmp_path):
    """The refusal's hint names --base floating, under which a free body (pybullet_data's
    1,050 jointless objects) computes; and it does build floating."""
    description = _variant(tmp_path, "pendulum", 'type="revolute"', 'type="fixed"')
    with pytest.raises(ModelError) as caught:
        build_model(description)
    assert caught.value.hint is not None and "--base floating" in caught.value.hint
    assert build_model(description, base="floating").joints == ()


def test_default_payload_frame_is_the_tool_flange():
    """The payload goes to the frame named like a tool: tool0 on both arms."""
    assert end_effector(load_description("ir6")) == "tool0"
    assert end_effector(load_description("scara")) == "tool0"


def test_payload_on_the_fixed_base_is_refused():
    """A payload on a frame welded to the world loads no joint: an input error."""
    with pytest.raises(InputError, match="fixed to the world"):
        build_model(load_description("ir6"), payload=Payload(1.0, "base_link"))


def test_payload_on_unknown_frame_lists_links():
    """An unknown payload frame names the links that exist."""
    with pytest.raises(InputError, match=r"no frame named 'gripper'.*tool0"):
        build_model(load_description("ir6"), payload=Payload(1.0, "gripper"))


def test_armature_for_unknown_joint_is_refused():
    """Rotor inertia for a joint that does not move is an input error listing joints."""
    with pytest.raises(InputError, match="--rotors: no moving joint named 'flange'"):
        build_model(load_description("ir6"), armature={"flange": 0.1})


def test_gravity_is_set_on_the_model():
    """The gravity vector reaches Pinocchio's model."""
    robot = build_model(load_description("pendulum"), gravity=(1.0, 2.0, 3.0))
    np.testing.assert_array_equal(robot.model.gravity.linear, [1.0, 2.0, 3.0])


def test_c_level_stderr_is_captured_not_leaked(capfd):
    """What C code writes to fd 2 inside captured_stderr is held, never printed."""
    import os

    from robodyn.model import captured_stderr

    with captured_stderr() as said:
        os.write(2, b"Error:   joint [j]: limit has no effort\n")
    assert "limit has no effort" in said.read()
    assert capfd.readouterr().err == ""


def test_urdfdom_words_drop_source_locations():
    """urdfdom's messages reach the user without its C++ file and line."""
    from robodyn.model import _urdfdom_words

    text = ("Error:   No name given for the robot.\n"
            "         at line 121 in /project/urdfdom/urdf_parser/src/model.cpp\n")
    assert _urdfdom_words(text) == "No name given for the robot."


def test_too_many_moving_joints_is_a_clear_error(tmp_path):
    """Pinocchio's data grows as n³: more than 150 moving joints is refused, not swapped."""
    links = "".join(f'<link name="l{i}"><inertial><mass value="1"/><inertia ixx="1" ixy="0" '
                    f'ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>' for i in range(152))
    joints = "".join(f'<joint name="j{i}" type="continuous"><parent link="l{i}"/>'
                     f'<child link="l{i + 1}"/></joint>' for i in range(151))
    urdf = tmp_path / "snake.urdf"
    urdf.write_text(f'<robot name="snake">{links}{joints}</robot>')
    with pytest.raises(ModelError, match="has 151 moving joints; robodyn models at most 150"):
        build_model(load_description(str(urdf)))


def test_end_effector_candidates_are_links_so_a_robot_without_foot_names_has_no_hint():
    """`loading.mobile_hint` skips the end-effector search when no link is named like a
    foot: valid because every candidate is a link's name. Checked on the whole corpus."""
    from robodyn.calc.loading import mobile_hint
    from robodyn.description.end_effector import tool_candidates
    from robodyn.errors import RobodynError

    from support import corpus_dir

    seen = legged = 0
    for path in sorted(corpus_dir().rglob("*.urdf")):
        try:
            robot = build_model(load_description(str(path), lenient=True))
        except RobodynError:
            continue
        description = robot.description
        links = {link.name for link in description.links}
        assert set(tool_candidates(description)) <= links, path.name
        legged += mobile_hint(robot) is not None
        seen += 1
    assert seen >= 50 and legged >= 5


OWN_FLOATING = """<robot name="own">
  <link name="world"/>
  <joint name="float" type="floating"><parent link="world"/><child link="trunk"/>
    <origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/></joint>
  <link name="trunk"><inertial><mass value="2"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="swing" type="revolute"><parent link="trunk"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit effort="10" velocity="1" lower="-1" upper="1"/></joint>
  <link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
"""


def test_an_own_floating_root_joint_takes_the_base_pose_as_the_world_pose(tmp_path):
    """A URDF's floating root joint whose <origin> lifts the trunk 1 m and turns it 90°
    about z: --base-pose is the trunk's pose in the world, as for a free-flyer, so the pose
    (0, 0, 1, yaw 90°) is the very state Pinocchio gives the raw URDF at its neutral
    configuration: the same centre of mass, joint torque and base wrench in world axes
    (the arm reaching along world y, its weight a moment about world x), not the origin
    composed with the pose a second time; a note says the <origin> is replaced."""
    import pinocchio as pin

    from robodyn.api import load

    path = tmp_path / "own.urdf"
    path.write_text(OWN_FLOATING)
    raw = pin.buildModelFromUrdf(str(path))
    data = raw.createData()
    q = pin.neutral(raw)
    q[7] = 0.3
    tau = pin.computeGeneralizedGravity(raw, data, q)
    pin.forwardKinematics(raw, data, q)
    R = data.oMi[1].rotation
    robot = load(str(path), base="floating")
    result = robot.gravity([0.3], base_pose="0 0 1 0 0 1.5707963267948966")
    np.testing.assert_allclose(result.info["com"], pin.centerOfMass(raw, data, q), atol=1e-12)
    np.testing.assert_allclose(result["tau"], tau[6:], atol=1e-12)
    np.testing.assert_allclose(result.info["base"]["wrench"], np.r_[R @ tau[:3], R @ tau[3:6]],
                               atol=1e-12)
    assert abs(result.info["base"]["wrench"][3]) > 0.9  # about world x
    assert robot.notes == [f"{path}:3: the floating root joint 'float' places 'trunk' at xyz "
                           "0 0 1 rpy 0 0 1.5708 in its <origin>; the base pose (--base-pose, "
                           "default the world origin) is that link's pose in the world and "
                           "replaces it"]
