"""The direct floating plant (one ABA of the state model per stage) against the general one.

A floating plant without contacts, mimic joints or a wrench integrates its state as the
configuration of a copy of the model with a translation + spherical root joint. The
general path converts to and from the free flyer's base-axes twist per stage and solves
the chart's Jacobian with LAPACK; both are the same equations, so one step agrees to
rounding and a run to what rounding does to the run (the general path moved by 1e-15 in
one start value moves as much).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from robodyn.api import load
from robodyn.dynamics.contacts import Contact
from robodyn.dynamics.simulation.controllers import NoTorque
from robodyn.dynamics.simulation.floating_plant import (
    FloatingPlant,
    inverse_right_jacobian,
)
from robodyn.dynamics.simulation.integrators import step
from robodyn.dynamics.simulation.loop import simulate
from robodyn.dynamics.simulation.whole_body import WholeBodyGravity
from robodyn.dynamics.wrench import Wrench

from support import corpus_urdf

Q0 = np.array([0.6, -1.2, 0.5, -1.0, 0.7, -1.3, 0.4, -0.9])
QD0 = np.array([1.0, -1.0, 0.5, 0.0, 0.0, 0.0, 2.0, 0.3])
_TURN = np.array([0.1, -0.05, 0.15, 0.98])
POSE = np.r_[0.0, 0.0, 1.0, _TURN / np.linalg.norm(_TURN)]
TWIST = np.array([0.1, 0.0, 1.0, 1.0, 2.0, 0.5])


def _plants(robot, friction: bool = False) -> tuple[FloatingPlant, FloatingPlant]:
    """The general plant (direct turned off) and the direct one, of one robot."""
    general, direct = FloatingPlant(robot, friction), FloatingPlant(robot, friction)
    assert direct.direct
    general.direct = False
    return general, direct


def _rubbing_quadruped(tmp_path: Path):
    """The bundled quadruped with viscous and Coulomb friction at every joint."""
    text = load("quadruped").model.description.text
    text = re.sub(r"(<joint\b[^>]*type=\"(revolute|continuous)\"[^>]*>)",
                  r'\1<dynamics damping="0.05" friction="0.1"/>', text)
    path = tmp_path / "rubbing.urdf"
    path.write_text(text)
    return load(str(path), base="floating").model


def _right_jacobian(delta: np.ndarray) -> np.ndarray:
    """Jr(δ) = I − (1 − cos θ)/θ² [δ]× + (θ − sin θ)/θ³ [δ]×², its coefficients in long
    double (their series below 0.01 rad), rounded to float64."""
    angle = np.sqrt(np.sum(np.asarray(delta, dtype=np.longdouble) ** 2))
    if angle < 0.01:
        a = 1 / np.longdouble(2) - angle**2 / 24 + angle**4 / 720
        b = 1 / np.longdouble(6) - angle**2 / 120 + angle**4 / 5040
    else:
        a = (1 - np.cos(angle)) / angle**2
        b = (angle - np.sin(angle)) / angle**3
    skew = pin.skew(delta)
    return np.eye(3) - float(a) * skew + float(b) * skew @ skew


@pytest.mark.parametrize("angle", [0.0, 1e-9, 1e-4, 9.99e-4, 1.001e-3, 0.02, 0.5, 2.0, 3.0])
def test_the_inverse_right_jacobian_solves_the_right_jacobian(angle):
    """Jr(δ)⁻¹ ω in closed form (its series below 1e-3 rad) solves Jr(δ) x = ω to 1e-15
    relative on both sides of the branch; Jr is Pinocchio's Jexp3 where that is accurate
    (its (1 − cos θ)/θ² loses digits at small angles: 1e-12 at 1e-4 rad)."""
    rng = np.random.default_rng(int(angle * 1e4))
    for _ in range(20):
        axis = rng.normal(size=3)
        delta = angle * axis / np.linalg.norm(axis)
        omega = rng.normal(size=3) * 10
        expected = np.linalg.solve(_right_jacobian(delta), omega)
        np.testing.assert_allclose(inverse_right_jacobian(delta, omega), expected,
                                   rtol=0, atol=2e-15 * np.abs(omega).max())
        if angle >= 0.02 or angle == 0.0:
            np.testing.assert_allclose(pin.Jexp3(delta), _right_jacobian(delta), rtol=0,
                                       atol=1e-14)


@pytest.mark.parametrize("integrator", ["rk4", "semi-implicit", "euler"])
@pytest.mark.parametrize("friction", [False, True])
def test_one_step_of_the_direct_plant_is_the_general_plants(tmp_path, integrator, friction):
    """From states along a tumbling fall, one step of either plant agrees to 1e-13 of the
    state's size (the rates, the positions on R³ × SO(3), the chart)."""
    robot = (_rubbing_quadruped(tmp_path) if friction
             else load("quadruped", base="floating", friction=False).model)
    general, direct = _plants(robot, friction)
    q, qd = FloatingPlant.start(POSE, TWIST, Q0, QD0)
    tau = np.linspace(-1.0, 1.0, len(Q0))
    for _ in range(30):
        results = []
        for plant in (general, direct):
            def f(t, q, v, plant=plant):
                return plant.accelerations(q, v, tau)
            np.testing.assert_allclose(direct.motion(q, qd, tau)[0], general.motion(q, qd, tau)[0],
                                       rtol=0, atol=1e-13 * 100)
            results.append(step(integrator, plant.integrate, f, 0.0, q, qd, 2e-3,
                                chart=plant.chart))
        (q_general, qd_general), (q_direct, qd_direct) = results
        np.testing.assert_allclose(q_direct, q_general, rtol=0, atol=1e-13)
        np.testing.assert_allclose(qd_direct, qd_general, rtol=0, atol=1e-13 * 10)
        q, qd = q_general, qd_general


def test_a_direct_run_is_the_general_run_to_rounding():
    """0.5 s of a tumbling fall: every recorded series of the direct run is the general
    run's within 1e-12 (relative to its size), the summary's series too (energies, the
    base's twist), and no more apart than the general run from itself moved by 1e-15."""
    robot = load("quadruped", base="floating", friction=False).model
    general, direct = _plants(robot)

    def run(plant, q0=Q0):
        state = FloatingPlant.start(POSE, TWIST, q0, QD0)
        return simulate(plant, NoTorque(len(Q0)), *state, dt=1e-3, steps=500)

    a, b = run(general), run(direct)
    moved = run(general, Q0 + np.r_[1e-15, np.zeros(len(Q0) - 1)])
    for key in ("q", "qd", "qdd", "tau", "base", "base_twist", "kinetic", "potential"):
        ours, theirs = getattr(b, key), getattr(a, key)
        scale = max(1.0, float(np.abs(theirs).max()))
        assert np.abs(ours - theirs).max() <= 1e-12 * scale, key
        assert np.abs(ours - theirs).max() <= max(
            10 * np.abs(getattr(moved, key) - theirs).max(), 1e-14 * scale), key


def test_the_direct_plant_keeps_the_general_path_where_it_must():
    """Contacts, a wrench or mimic joints keep the general path (constrained dynamics)."""
    robot = load("quadruped", base="floating").model
    assert FloatingPlant(robot).direct
    assert not FloatingPlant(robot, contacts=[Contact("FL_foot", "point")]).direct
    push = Wrench("FL_foot", np.array([0.0, 0.0, 1.0]), np.zeros(3), "local-world-aligned")
    assert not FloatingPlant(robot, wrench=push).direct


@pytest.mark.parametrize("name", ["quadruped", "ur5"])
def test_the_direct_holding_torques_are_the_general_ones_bit_for_bit(name):
    """gravity and pd-gravity without contacts: the holding torques of a direct plant (the
    base's columns of M by one take) are `_joint_torques`' with the base free, bit for
    bit, at tumbling poses."""
    path = "quadruped" if name == "quadruped" else str(
        corpus_urdf("ur_description/urdf/ur5_robot.urdf"))
    robot = load(path, base="floating").model
    plant = FloatingPlant(robot)
    fast = WholeBodyGravity(plant, np.zeros(len(robot.joints)), None)
    assert fast._columns is not None
    rng = np.random.default_rng(3)
    for _ in range(10):
        turn = rng.normal(size=4)
        pose = np.r_[rng.normal(size=3), turn / np.linalg.norm(turn)]
        q = np.r_[pose, rng.uniform(-2.0, 2.0, len(robot.joints))]
        config = robot.configuration(q[7:], q[:7])
        full = np.array(pin.computeGeneralizedGravity(robot.model, robot.data, config))
        expected = fast._joint_torques(config, full + np.zeros(robot.model.nv), base_free=True)
        assert np.array_equal(fast.holding(q), expected)
