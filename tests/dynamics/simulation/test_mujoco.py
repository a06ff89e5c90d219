"""Simulated runs against MuJoCo's: same model, same integrator, same step.

MuJoCo's damping, armature and friction loss are zeroed (tests/support.py) and robodyn's
friction is off. robodyn's "semi-implicit" is MuJoCo's mjINT_EULER (q̇ first, then q with
the new q̇; without damping there is nothing implicit in it) and "rk4" is mjINT_RK4.
"""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.api import load

from support import DATA, coupling, mujoco_model, mujoco_state

mujoco = pytest.importorskip("mujoco")

INTEGRATORS = {"semi-implicit": "mjINT_EULER", "rk4": "mjINT_RK4"}


def _mujoco_run(robot, integrator, q0, qd0, steps, dt=1e-3, force=None):
    """MuJoCo's positions (steps + 1, n) from (q0, q̇0) with τ = 0 (and a body force)."""
    model = mujoco_model(robot.model.description.text)
    model.opt.integrator = getattr(mujoco.mjtIntegrator, INTEGRATORS[integrator])
    model.opt.timestep = dt
    data, _ = mujoco_state(model, robot.joints, np.asarray(q0, float), np.asarray(qd0, float))
    if force is not None:
        body, vector = force
        data.xfrc_applied[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)] = vector
    addresses = [model.joint(name).qposadr[0] for name in robot.joints]
    rows = [data.qpos[addresses].copy()]
    for _ in range(steps):
        mujoco.mj_step(model, data)
        rows.append(data.qpos[addresses].copy())
    return np.array(rows)


CASES = [
    ("pendulum", [1.0], [0.0]),
    ("two_link_arm", [0.3, -0.5], [0.0, 0.0]),
    ("ir6", [0.1, -1.0, 1.2, -0.4, 0.3, 0.2], [0.0] * 6),
    ("scara", [0.4, -0.8, 0.05, 0.3], [0.0] * 4),
]


@pytest.mark.parametrize("integrator", list(INTEGRATORS))
@pytest.mark.parametrize("name, q0, qd0", CASES, ids=[c[0] for c in CASES])
def test_zero_torque_from_rest_matches_mujoco(name, q0, qd0, integrator):
    """τ = 0 from rest for 1 s at 1 ms: q(t) equals MuJoCo's to 1e-9 rad at every step."""
    robot = load(name, friction=False)
    run = robot.simulate(q0=q0, qd0=qd0, duration=1.0, dt=1e-3, integrator=integrator).run
    expected = _mujoco_run(robot, integrator, q0, qd0, 1000)
    assert np.abs(run.q - expected).max() < 1e-9
    assert np.abs(run.q[-1] - run.q[0]).max() > 0.1  # it did move


@pytest.mark.parametrize("integrator", list(INTEGRATORS))
def test_a_spinning_continuous_joint_matches_mujoco(integrator):
    """ir6 thrown with its continuous wrist_3 at 10 rad/s: unwrapped angles agree with
    MuJoCo's hinge past ±π."""
    robot = load("ir6", friction=False)
    q0, qd0 = [0.0, -1.2, 1.0, 0.2, 0.5, 2.9], [0.5, -0.3, 0.2, 1.0, -1.0, 10.0]
    run = robot.simulate(q0=q0, qd0=qd0, duration=1.0, integrator=integrator).run
    expected = _mujoco_run(robot, integrator, q0, qd0, 1000)
    assert run.q[:, 5].max() > np.pi + 1
    assert np.abs(run.q - expected).max() < 1e-9


@pytest.mark.parametrize("integrator", list(INTEGRATORS))
def test_a_wrench_at_a_frame_matches_mujocos_applied_force(integrator):
    """A constant force the robot exerts at the two-link arm's tip (at link2's centre of
    mass) acts as MuJoCo's xfrc_applied of the opposite force on link2."""
    robot = load("two_link_arm", friction=False)
    force = np.array([3.0, 0.0, -5.0])
    run = robot.simulate(q0="0.3 -0.5", duration=1.0, integrator=integrator, frame="tip",
                         force=force).run
    expected = _mujoco_run(robot, integrator, [0.3, -0.5], [0, 0], 1000,
                           force=("link2", np.concatenate([-force, np.zeros(3)])))
    assert np.abs(run.q - expected).max() < 1e-9


def _coupled_rk4(model, G, offset, q, v, dt, steps):
    """RK4 of MuJoCo's uncoupled dynamics projected through G: Gᵀ M G q̈ = −Gᵀ h."""
    data = mujoco.MjData(model)

    def acceleration(q, v):
        for j in range(model.njnt):
            data.qpos[model.jnt_qposadr[j]] = (G @ q + offset)[model.jnt_dofadr[j]]
        data.qvel[:] = G @ v
        mujoco.mj_forward(model, data)
        M = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, M)
        return np.linalg.solve(G.T @ M @ G, -G.T @ data.qfrc_bias)

    rows = [q.copy()]
    for _ in range(steps):
        k1 = (v, acceleration(q, v))
        k2 = (v + dt / 2 * k1[1], acceleration(q + dt / 2 * k1[0], v + dt / 2 * k1[1]))
        k3 = (v + dt / 2 * k2[1], acceleration(q + dt / 2 * k2[0], v + dt / 2 * k2[1]))
        k4 = (v + dt * k3[1], acceleration(q + dt * k3[0], v + dt * k3[1]))
        q = q + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v = v + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        rows.append(q.copy())
    return np.array(rows)


def test_a_robot_with_mimic_joints_moves_as_mujocos_projected_dynamics():
    """mimic_chain (mimic of a mimic, a prismatic follower, a continuous joint) released
    with τ = 0 follows MuJoCo's uncoupled dynamics projected through the coupling G."""
    text = (DATA / "mimic_chain.urdf").read_text()
    robot = load(str(DATA / "mimic_chain.urdf"), friction=False)
    model = mujoco_model(text)
    G, offset = coupling(text, robot.joints, model)
    q0, qd0 = np.array([0.3, 0.5]), np.array([1.0, 2.0])
    run = robot.simulate(q0=q0, qd0=qd0, duration=0.5).run
    expected = _coupled_rk4(model, G, offset, q0, qd0, 1e-3, 500)
    assert np.abs(run.q - expected).max() < 1e-9
