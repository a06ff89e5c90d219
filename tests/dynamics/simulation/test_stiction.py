"""Stick–slip's fast system and solve against the straightforward per-stage formulation.

Without mimic joints or a wrench, StickSlip takes M(q) out of one crba by an index made
once and the other terms from one rnea of the same configuration, and picks the free
block with integer takes. The straightforward formulation (written out here as it was:
`mass_matrix`, `required_torques`, boolean `np.ix_`) must give the same bits.
"""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.api import load
from robodyn.dynamics.simulation.controllers import GravityCompensation
from robodyn.dynamics.simulation.loop import Plant, simulate
from robodyn.dynamics.simulation.stiction import StickSlip
from robodyn.dynamics.terms import mass_matrix, required_torques

from support import corpus_dir

#: 101 joints, 16 with Coulomb friction, continuous wheels (example-robot-data)
TIAGO = str(corpus_dir() / "tiago_description/robots/tiago_dual.urdf")


def _straightforward(stick: StickSlip, q, qd, tau) -> np.ndarray:
    """q̈ of the set-valued law as first written: M and the other terms per call, the free
    block by boolean ix_, the joint needing most beyond its level released first."""
    robot = stick.robot
    at_rest = stick.sticky & (qd == 0)
    others = required_torques(robot, q, qd, np.zeros_like(qd), friction=True)
    M, rest = mass_matrix(robot, q), tau - others
    held = at_rest.copy()
    while True:
        free = ~held
        qdd = np.zeros(len(rest))
        if free.any():
            qdd[free] = np.linalg.solve(M[np.ix_(free, free)], rest[free])
        excess = np.where(held, np.abs(rest - M @ qdd) - stick.levels, -np.inf)
        if not held.any() or excess.max() <= 0:
            return qdd
        held[int(np.argmax(excess))] = False


@pytest.mark.parametrize("name", [TIAGO, "ir6", "scara"],
                         ids=["tiago_dual", "ir6", "scara"])
def test_the_stick_slip_accelerations_are_the_straightforward_ones_bit_for_bit(name):
    """Random states with some sticky joints at rest (some held, some released): the
    same q̈ bit for bit, and the same M and remaining torques as mass_matrix and
    required_torques."""
    robot = load(name).model
    stick = StickSlip(robot, None)
    if not stick.sticky.any():
        pytest.skip(f"{name} has no Coulomb friction")
    rng = np.random.default_rng(7)
    n = len(robot.joints)
    for scale in (0.0, 0.01, 1.0, 30.0):
        q = rng.uniform(-1.0, 1.0, n)
        qd = rng.normal(size=n)
        qd[rng.random(n) < 0.6] = 0.0
        tau = required_torques(robot, q, np.zeros(n), np.zeros(n), friction=False)
        tau += scale * rng.normal(size=n)
        M, rest = stick._system(q, qd, tau)
        assert np.array_equal(M, mass_matrix(robot, q))
        assert np.array_equal(rest, tau - required_torques(robot, q, qd, np.zeros(n)))
        assert np.array_equal(stick.accelerations(q, qd, tau),
                              _straightforward(stick, q, qd, tau))


def test_a_run_held_by_friction_is_the_straightforward_run_bit_for_bit():
    """tiago_dual under gravity compensation, 20 RK4 steps: every row of the run is the
    run whose plant uses the straightforward formulation."""
    robot = load(TIAGO).model
    q0 = np.linspace(-0.2, 0.2, len(robot.joints))

    def run(straight: bool):
        plant = Plant(robot, True)
        assert plant.stiction is not None
        if straight:
            stick = plant.stiction
            stick.accelerations = lambda q, qd, tau: _straightforward(stick, q, qd, tau)
        law = GravityCompensation(robot, q0, None)
        return simulate(plant, law, q0, np.zeros(len(q0)), dt=1e-3, steps=20)

    fast, straight = run(False), run(True)
    for key in ("q", "qd", "qdd", "tau", "stuck", "kinetic", "potential"):
        assert np.array_equal(getattr(fast, key), getattr(straight, key)), key
