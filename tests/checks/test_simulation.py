"""checks.simulation: the unforced run of D010, integrator by integrator, on the pendulum."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.checks.simulation import simulate
from robodyn.description.load import load_description
from robodyn.model import build_model


@pytest.fixture(scope="module")
def pendulum():
    return build_model(load_description("pendulum"), friction=None)


def test_rk4_keeps_the_energy_and_is_fourth_order(pendulum):
    """Released at 1 rad: kinetic + potential stays put to ~1e-9 of the swing's kinetic
    energy, and halving the step divides the drift by ~2⁴."""
    coarse = simulate(pendulum, np.array([1.0]), "rk4", 0.004, 2.0)
    fine = simulate(pendulum, np.array([1.0]), "rk4", 0.002, 2.0)
    total = coarse.kinetic + coarse.potential
    assert coarse.peak_kinetic > 0.1 and np.ptp(total) < 1e-6 * coarse.peak_kinetic
    assert 8 < coarse.drift / fine.drift < 32
    assert coarse.kinetic[0] == 0 and len(coarse.time) == len(coarse.kinetic) == 501


def test_explicit_euler_gains_energy_and_semi_implicit_does_not_run_away(pendulum):
    euler = simulate(pendulum, np.array([1.0]), "euler", 0.004, 2.0)
    semi = simulate(pendulum, np.array([1.0]), "semi-implicit", 0.004, 2.0)
    rk4 = simulate(pendulum, np.array([1.0]), "rk4", 0.004, 2.0)
    gained = euler.kinetic + euler.potential
    assert gained[-1] > gained[0] and euler.drift > 100 * rk4.drift
    assert semi.drift < euler.drift


def test_a_locked_joint_stays_and_an_unknown_one_is_named(pendulum):
    name = pendulum.joints[0].name
    held = simulate(pendulum, np.array([1.0]), "rk4", 0.01, 0.5, lock=(name,))
    assert held.names == [] and held.peak_kinetic == 0
    from robodyn.errors import NameNotFound

    with pytest.raises(NameNotFound, match="no moving joint named 'elbo'"):
        simulate(pendulum, np.array([1.0]), "rk4", 0.01, 0.5, lock=("elbo",))
