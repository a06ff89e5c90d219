"""The identification on closed forms: a pendulum's m·l and I from noise-free data."""

from __future__ import annotations

import numpy as np

from robodyn.calc.identify import identify
from support_identify import write_run

G = 9.81


def pendulum_run(path, m_l: float, inertia: float, damping: float, friction: float,
                 offset: float = 0.0):
    """A noise-free run of the closed-form pendulum τ = I q̈ + m g l sin q + b q̇ + c sgn q̇."""
    t = np.arange(0, 20, 0.01)
    q = 0.8 * np.sin(1.3 * t) + 0.5 * np.sin(2.9 * t + 1.0) + 0.3 * np.sin(4.1 * t + 2.0)
    qd = 0.8 * 1.3 * np.cos(1.3 * t) + 0.5 * 2.9 * np.cos(2.9 * t + 1.0) \
        + 0.3 * 4.1 * np.cos(4.1 * t + 2.0)
    qdd = -0.8 * 1.69 * np.sin(1.3 * t) - 0.5 * 2.9**2 * np.sin(2.9 * t + 1.0) \
        - 0.3 * 4.1**2 * np.sin(4.1 * t + 2.0)
    tau = inertia * qdd + m_l * G * np.sin(q) + damping * qd + friction * np.sign(qd) + offset
    columns = "t,q_pivot,qd_pivot,qdd_pivot,tau_pivot"
    np.savetxt(path, np.column_stack([t, q, qd, qdd, tau]), delimiter=",", header=columns,
               comments="", fmt="%.17g")
    return str(path)


def test_pendulum_m_l_and_inertia_exactly(tmp_path):
    """Noise-free data of a pendulum 50 % heavier and longer than its URDF: the base
    parameters m·l (mz of the bob, −m·l) and I about the pivot come out exactly."""
    m_l, inertia = 1.3 * 0.7, 1.3 * 0.7**2 + 0.002
    run = pendulum_run(tmp_path / "swing.csv", m_l, inertia, 0.2, 0.15, 0.05)
    found = identify("pendulum", [run], holdout="20%")
    by_words = {b.words: b for b in found.base}
    mz = next(b for w, b in by_words.items() if w.startswith("mz:bob"))
    iyy = next(b for w, b in by_words.items() if "Iyy:bob" in w)
    assert np.isclose(mz.consistent, -m_l, rtol=1e-5)
    assert np.isclose(iyy.consistent, inertia, rtol=1e-5)
    values = found.joint_values[0]
    assert np.isclose(values.viscous[1], 0.2, rtol=1e-4)
    assert np.isclose(values.coulomb[1], 0.15, rtol=1e-4)
    assert np.isclose(values.offset[1], 0.05, rtol=1e-3)
    assert found.holdout.rms_after[0] < 1e-4 * found.holdout.rms_before[0]


def test_write_run_helper_columns(tmp_path):
    """The synthetic-run writer puts t, q, q̇ and τ columns in that order."""
    path = write_run(tmp_path / "r.csv", ["a"], np.arange(3.0), np.zeros((3, 1)),
                     np.ones((3, 1)), np.full((3, 1), 2.0))
    assert path.read_text().splitlines()[0] == "t,q_a,qd_a,tau_a"
