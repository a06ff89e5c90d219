"""robodyn against an independent engine: MuJoCo on the same URDFs.

MuJoCo's damping, armature and friction loss are zeroed and robodyn's friction is off,
so both compute the rigid-body dynamics alone; they must agree to ~1e-12 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.description.load import load_description
from robodyn.dynamics import (
    Wrench,
    forward_dynamics,
    inverse_dynamics,
    mass_matrix,
    wrench_torques,
)
from robodyn.model import build_model

from support import corpus_urdf, mujoco_model, mujoco_state, sample

mujoco = pytest.importorskip("mujoco")

CORPUS = [  # example-robot-data URDFs MuJoCo accepts as written, none with mimic joints
    "ur_description/urdf/ur5_robot.urdf",
    "ur_description/urdf/ur10_robot.urdf",
    "ur_description/urdf/ur3_gripper.urdf",
    "kinova_description/robots/kinova.urdf",
    "xarm_description/urdf/xarm7.urdf",
    "z1_description/urdf/z1.urdf",
    "so_arm_description/urdf/so100.urdf",
    "so_arm_description/urdf/so101.urdf",
    "talos_data/robots/talos_left_arm.urdf",
    "talos_data/robots/talos_reduced.urdf",
    "solo_description/robots/solo12.urdf",
    "go2_description/urdf/go2.urdf",
    "laikago_description/urdf/laikago.urdf",
    "bolt_description/robots/bolt.urdf",
    "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "simple_humanoid_description/urdf/simple_humanoid.urdf",
    "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
    "asr_twodof_description/urdf/TwoDofs.urdf",
    "alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf",
    "hextilt_description/urdf/hextilt_flying_arm_5.urdf",
    "borinot_description/urdf/borinot_flying_arm_2.urdf",
]
SAMPLES = ["pendulum", "two_link_arm", "ir6", "scara"]
CASES = [pytest.param(str(sample(n)), id=n) for n in SAMPLES] + [
    pytest.param(p, id=p.rsplit("/", 1)[-1].removesuffix(".urdf")) for p in CORPUS]
TOLERANCE = 1e-11


def _path(case: str) -> str:
    return case if case.startswith("/") else str(corpus_urdf(case))


def _relative(actual, expected):
    return np.abs(np.asarray(actual) - expected).max() / max(1.0, np.abs(expected).max())


def _states(robot, rng, count=5):
    """Random states within the joint limits (±π where there are none)."""
    lower = np.array([j.lower if j.lower is not None else -np.pi for j in robot.joints])
    upper = np.array([j.upper if j.upper is not None else np.pi for j in robot.joints])
    upper = np.where(upper > lower, upper, lower + 1.0)
    for _ in range(count):
        yield (rng.uniform(lower, upper), rng.uniform(-2, 2, len(lower)),
               rng.uniform(-3, 3, len(lower)))


@pytest.fixture(scope="module")
def loaded():
    """(robodyn model, MuJoCo model) per case, built once."""
    cache = {}

    def get(case):
        if case not in cache:
            robot = build_model(load_description(_path(case)))
            cache[case] = (robot, mujoco_model(robot.description.text))
        return cache[case]
    return get


@pytest.mark.parametrize("case", CASES)
def test_inverse_dynamics_matches_mj_inverse(case, loaded, rng):
    """τ from robodyn equals MuJoCo's qfrc_inverse at random states."""
    robot, model = loaded(case)
    assert model.nv == len(robot.joints)
    for q, v, a in _states(robot, rng):
        data, dofs = mujoco_state(model, robot.names, q, v, a)
        mujoco.mj_inverse(model, data)
        tau = inverse_dynamics(robot, q, v, a, friction=False).tau
        assert _relative(tau, data.qfrc_inverse[dofs]) < TOLERANCE


@pytest.mark.parametrize("case", CASES)
def test_mass_matrix_matches_mj_fullm(case, loaded, rng):
    """M(q) from robodyn equals MuJoCo's dense mass matrix."""
    robot, model = loaded(case)
    for q, v, _ in _states(robot, rng, 3):
        data, dofs = mujoco_state(model, robot.names, q, v)
        mujoco.mj_forward(model, data)
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        assert _relative(mass_matrix(robot, q), full[np.ix_(dofs, dofs)]) < TOLERANCE


@pytest.mark.parametrize("case", CASES)
def test_forward_dynamics_matches_mj_forward(case, loaded, rng):
    """q̈ from robodyn's ABA equals MuJoCo's qacc under the same applied torques."""
    robot, model = loaded(case)
    for q, v, _ in _states(robot, rng, 3):
        tau = rng.uniform(-5, 5, len(robot.joints))
        data, dofs = mujoco_state(model, robot.names, q, v)
        data.qfrc_applied[dofs] = tau
        mujoco.mj_forward(model, data)
        qdd = forward_dynamics(robot, q, v, tau, friction=False)
        # q̈ inherits M's conditioning; compare the torques it implies instead.
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        sub = full[np.ix_(dofs, dofs)]
        assert _relative(sub @ qdd, sub @ data.qacc[dofs]) < 1e-9


@pytest.mark.parametrize("case", CASES)
def test_wrench_torques_match_mj_jac(case, loaded, rng):
    """Jᵀ F at the deepest link (world-aligned) equals MuJoCo's mj_jac transposed times F."""
    robot, model = loaded(case)
    link = robot.description.joints[-1].child
    for q, v, _ in _states(robot, rng, 3):
        force, moment = rng.normal(size=3), rng.normal(size=3)
        data, dofs = mujoco_state(model, robot.names, q, v)
        mujoco.mj_forward(model, data)
        body = model.body(link).id
        jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jac(model, data, jacp, jacr, data.xpos[body], body)
        expected = jacp[:, dofs].T @ force + jacr[:, dofs].T @ moment
        tau = wrench_torques(robot, q, Wrench(link, force, moment, "local-world-aligned"))
        assert _relative(tau, expected) < TOLERANCE


def test_mimic_joint_torque_is_the_projection_of_mujocos(rng):
    """panda's mimic finger: robodyn's τ on the driving joint = MuJoCo's τ on both fingers."""
    robot = build_model(load_description(str(corpus_urdf("panda_description/urdf/panda.urdf"))))
    model = mujoco_model(robot.description.text)
    assert len(robot.joints) == 8 and model.nv == 9  # MuJoCo treats the mimic as free
    names = [*robot.names, "panda_finger_joint2"]
    for q, v, a in _states(robot, rng):
        q9, v9, a9 = (np.append(x, x[-1]) for x in (q, v, a))  # multiplier 1, offset 0
        data, dofs = mujoco_state(model, names, q9, v9, a9)
        mujoco.mj_inverse(model, data)
        expected = data.qfrc_inverse[dofs]
        projected = np.append(expected[:7], expected[7] + expected[8])
        tau = inverse_dynamics(robot, q, v, a, friction=False).tau
        assert _relative(tau, projected) < TOLERANCE
