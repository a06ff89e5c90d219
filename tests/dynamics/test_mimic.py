"""Coupled (mimic) joints against MuJoCo's uncoupled model projected through G.

G and its offsets are built here from yourdfpy's reading of each URDF's <mimic> tags, and
M, the bias and gravity from MuJoCo: τ = Gᵀ (M G q̈ + h), M_c = Gᵀ M G, q̈ = M_c⁻¹ (τ − Gᵀ h).
robodyn must give the same numbers, its terms must sum to τ, and forward must invert
inverse.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robodyn.api import load

from support import DATA, corpus_urdf, coupling, mujoco_model

mujoco = pytest.importorskip("mujoco")

ROBOTS = [
    str(DATA / "mimic_chain.urdf"),
    "panda_description/urdf/panda.urdf",
    "baxter_description/urdf/baxter.urdf",
    "pr2_description/urdf/pr2.urdf",
    "tiago_pro_description/robots/tiago_pro.urdf",
    "romeo_description/urdf/romeo.urdf",
    "talos_data/robots/talos_full_v2.urdf",
]
TOLERANCE = 1e-10


def _path(case: str) -> str:
    return case if case.startswith("/") else str(corpus_urdf(case))


@pytest.fixture(scope="module", params=ROBOTS, ids=lambda c: Path(c).stem)
def case(request):
    """(robodyn Robot without friction, MuJoCo model, G, offset) for one robot."""
    path = _path(request.param)
    text = Path(path).read_text()
    robot = load(path, friction=False)
    model = mujoco_model(text, any_inertia=True)
    G, offset = coupling(text, robot.joints, model)
    return robot, model, G, offset


def _state(robot, rng):
    n = len(robot.joints)
    lower = np.array([-1.0 if j.lower is None else j.lower for j in robot.model.joints])
    upper = np.array([1.0 if j.upper is None else j.upper for j in robot.model.joints])
    upper = np.where(upper > lower, upper, lower + 0.1)
    return rng.uniform(lower, upper), rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)


def _mujoco_terms(model, G, offset, q, v, a):
    """MuJoCo's M, bias h = C q̇ + g and gravity g of the uncoupled model at the coupled
    state (q_full = G q + offset, v_full = G v), and its τ = M a_full + h."""
    data = mujoco.MjData(model)
    data.qpos[:] = 0.0
    for j in range(model.njnt):
        data.qpos[model.jnt_qposadr[j]] = (G @ q + offset)[model.jnt_dofadr[j]]
    data.qvel[:] = G @ v
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    bias = data.qfrc_bias.copy()
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    gravity = data.qfrc_bias.copy()
    return M, bias, gravity, M @ (G @ a) + bias


def test_mimic_models_have_mimic_joints(case):
    """Each robot here does couple joints (else the test would prove nothing)."""
    robot, _, G, _ = case
    assert robot.model.mimics and (np.abs(G).sum(axis=1) > 0).sum() > len(robot.joints)


def test_inverse_and_its_terms_equal_the_projected_uncoupled_model(case, rng):
    """τ = Gᵀ τ_full, M = Gᵀ M_full G, g and C q̇ projected: equal to MuJoCo's, summing to τ."""
    robot, model, G, offset = case
    for _ in range(3):
        q, v, a = _state(robot, rng)
        M_full, bias, gravity, tau_full = _mujoco_terms(model, G, offset, q, v, a)
        result = robot.inverse(q, v, a, terms=True, matrices=True)
        scale = max(1.0, np.abs(G.T @ tau_full).max())
        np.testing.assert_allclose(result["tau"], G.T @ tau_full, rtol=0, atol=TOLERANCE * scale)
        np.testing.assert_allclose(result["mass_matrix"], G.T @ M_full @ G, rtol=0,
                                   atol=TOLERANCE * max(1.0, np.abs(M_full).max()))
        np.testing.assert_allclose(result["gravity"], G.T @ gravity, rtol=0,
                                   atol=TOLERANCE * scale)
        np.testing.assert_allclose(result["coriolis"], G.T @ (bias - gravity), rtol=0,
                                   atol=TOLERANCE * scale)
        total = sum(result[k] for k in ("inertial", "coriolis", "gravity", "external",
                                        "friction"))
        np.testing.assert_allclose(total, result["tau"], rtol=0, atol=TOLERANCE * scale)


def test_forward_equals_the_projected_solve_and_inverts_inverse(case, rng):
    """q̈ = (Gᵀ M G)⁻¹ (τ − Gᵀ h) from MuJoCo's matrices; inverse(forward(τ)) = τ."""
    robot, model, G, offset = case
    q, v, _ = _state(robot, rng)
    tau = rng.uniform(-5, 5, len(robot.joints))
    M_full, bias, _, _ = _mujoco_terms(model, G, offset, q, v, np.zeros(len(robot.joints)))
    coupled = G.T @ M_full @ G
    if np.linalg.eigvalsh(coupled)[0] <= 1e-9 * np.abs(coupled).max():
        with pytest.raises(Exception, match="the mass matrix is singular"):
            robot.forward(q, v, tau)
        return  # romeo's massless fingers: forward is refused, tested below
    expected = np.linalg.solve(coupled, tau - G.T @ bias)
    qdd = robot.forward(q, v, tau)["qdd"]
    np.testing.assert_allclose(qdd, expected, rtol=1e-8, atol=1e-8 * np.abs(expected).max())
    back = robot.inverse(q, v, qdd)["tau"]
    np.testing.assert_allclose(back, tau, rtol=0, atol=TOLERANCE * max(1.0, np.abs(tau).max()))


def test_mimic_chain_offsets_reach_pinocchio():
    """A mimic of a mimic: slide = 0.01·(0.5·q1 + 0.2) + 0.001 in Pinocchio's q."""
    robot = load(str(DATA / "mimic_chain.urdf"))
    assert robot.joints == ["j1", "spin"]
    q = robot.model.configuration(np.array([0.7, 1.1]))
    slide = next(m for m in robot.model.mimics if m.name == "slide")
    assert q[slide.idx_q] == pytest.approx(0.01 * (0.5 * 0.7 + 0.2) + 0.001, rel=1e-15)
    twist = next(m for m in robot.model.mimics if m.name == "twist")
    assert q[twist.idx_q] == pytest.approx(-1.1, rel=1e-15)
