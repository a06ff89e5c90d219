"""RK4 of a floating base is fourth order: a torque-free symmetric top against its closed form.

A rigid body with I = diag(I1, I1, I3), started unrotated at world angular velocity ω0,
keeps its angular momentum L (world): R(t) = exp(t |L|/I1 [l]×) exp(t β [e3]×) with
l = L/|L| and β = l_z |L| (I1 − I3) / (I1 I3) (precession about L, spin about its axis).
The base's centre moves on a straight line (no gravity).
"""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.api import load
from robodyn.dynamics.base import rotation
from robodyn.dynamics.simulation.integrators import step

I1, I3, MASS = 0.1, 0.25, 2.0
OMEGA = np.array([1.0, 0.5, 3.0])  # [rad/s], world axes at t = 0
VELOCITY = np.array([0.1, 0.0, 0.2])  # [m/s]
TOP = f"""<robot name="top"><link name="body"><inertial><origin xyz="0 0 0"/>
<mass value="{MASS}"/><inertia ixx="{I1}" iyy="{I1}" izz="{I3}" ixy="0" ixz="0" iyz="0"/>
</inertial></link></robot>"""


def _closed_form(t: float) -> np.ndarray:
    """The top's rotation at t [s] (torque-free, started at R = I)."""
    import pinocchio as pin

    momentum = np.diag([I1, I1, I3]) @ OMEGA
    size = float(np.linalg.norm(momentum))
    axis = momentum / size
    beta = axis[2] * size * (I1 - I3) / (I1 * I3)
    return pin.exp3(t * size / I1 * axis) @ pin.exp3(t * beta * np.array([0.0, 0.0, 1.0]))


def _errors(tmp_path, integrator: str, steps: tuple[float, ...]) -> list[float]:
    """The final rotation's angle from the closed form [rad] at each dt, over 0.5 s."""
    import pinocchio as pin

    urdf = tmp_path / "top.urdf"
    urdf.write_text(TOP)
    robot = load(str(urdf), base="floating", gravity="0 0 0")
    twist = " ".join(f"{v:g}" for v in np.concatenate([VELOCITY, OMEGA]))
    errors = []
    for dt in steps:
        run = robot.simulate([], base_twist=twist, duration=0.5, dt=dt,
                             integrator=integrator).run
        assert np.abs(run.base[-1, :3] - 0.5 * VELOCITY).max() < 1e-12
        errors.append(float(np.linalg.norm(pin.log3(_closed_form(0.5).T
                                                      @ rotation(run.base[-1])))))
    return errors


def test_rk4_on_a_tumbling_top_is_fourth_order(tmp_path):
    """The rotation error falls ×16 per halved step (4, 2, 1 ms), against the closed form
    (the stages combined in one chart; mixing stage velocities gave ×4)."""
    errors = _errors(tmp_path, "rk4", (4e-3, 2e-3, 1e-3))
    ratios = [errors[k] / errors[k + 1] for k in range(len(errors) - 1)]
    assert min(ratios) > 12, (errors, ratios)
    assert errors[-1] < 1e-11


def test_semi_implicit_stays_first_order_on_the_top(tmp_path):
    """The chart is RK4's: the semi-implicit step is still MuJoCo's Euler (×2 per halving)."""
    errors = _errors(tmp_path, "semi-implicit", (2e-3, 1e-3))
    assert errors[0] / errors[1] == pytest.approx(2, rel=0.1)


def _textbook_rk4(f, t, q, v, dt):
    """The classical RK4 on a flat (q, q̇), written out independently."""
    k1q, k1v = v, f(t, q, v)
    k2q, k2v = v + dt / 2 * k1v, f(t + dt / 2, q + dt / 2 * k1q, v + dt / 2 * k1v)
    k3q, k3v = v + dt / 2 * k2v, f(t + dt / 2, q + dt / 2 * k2q, v + dt / 2 * k2v)
    k4q, k4v = v + dt * k3v, f(t + dt, q + dt * k3q, v + dt * k3v)
    return (q + dt * (k1q + 2 * k2q + 2 * k3q + k4q) / 6,
            v + dt * (k1v + 2 * k2v + 2 * k3v + k4v) / 6)


def test_a_flat_state_gets_the_textbook_step_bit_for_bit():
    """Without a chart (fixed bases, the user's joints) RK4 is the classical scheme to the
    last bit (a pendulum-like q̈ = −sin q − 0.1 q̇ from several states)."""
    def f(t, q, v):
        return -np.sin(q) - 0.1 * v + 0.01 * t

    rng = np.random.default_rng(3)
    for _ in range(20):
        q, v = rng.normal(size=3), rng.normal(size=3)
        got = step("rk4", lambda q, d: q + d, f, 0.2, q, v, 0.01)
        expected = _textbook_rk4(f, 0.2, q, v, 0.01)
        assert np.array_equal(got[0], expected[0]) and np.array_equal(got[1], expected[1])
