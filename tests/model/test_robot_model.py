"""RobotModel's coordinates: the index maps made once against Pinocchio's own integrate."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from robodyn.api import load

DATA = Path(__file__).resolve().parents[1] / "data"
ROBOTS = ["ir6", "scara", "two_link_arm", str(DATA / "mimic_chain.urdf")]


def _by_integrate(model, q):  # type: ignore[no-untyped-def]
    """Pinocchio's configuration of user positions: neutral ⊕ (G q + offset)."""
    offset = np.zeros(model.model.nv)
    for joint in model.mimics:
        offset[joint.idx_v] = joint.offset
    return pin.integrate(model.model, pin.neutral(model.model), model.coupling @ q + offset)


@pytest.mark.parametrize("name", ROBOTS)
def test_a_configuration_is_pinocchios_integrate_of_the_joint_values(name):
    """configuration(q) and configurations(rows) equal pin.integrate from neutral (continuous
    joints as cos, sin; mimic joints through their coupling) to rounding."""
    model = load(name).model
    rng = np.random.default_rng(3)
    rows = rng.uniform(-3, 3, (5, len(model.joints)))
    batch = model.configurations(rows)
    for i, q in enumerate(rows):
        expected = _by_integrate(model, q)
        assert np.abs(model.configuration(q) - expected).max() < 1e-12
        assert np.abs(batch[:, i] - expected).max() < 1e-12


@pytest.mark.parametrize("name", ROBOTS)
def test_expand_reduce_and_gather_are_the_coupling_matrix(name):
    """expand is G v, reduce Gᵀ τ, gather the user's joints' entries, on any robot."""
    model = load(name).model
    rng = np.random.default_rng(4)
    v, tau = rng.normal(size=len(model.joints)), rng.normal(size=model.model.nv)
    G = model.coupling
    assert np.allclose(model.expand(v), G @ v, rtol=0, atol=1e-15)
    assert np.allclose(model.reduce(tau), G.T @ tau, rtol=0, atol=1e-15)
    order = [j.idx_v for j in model.joints]
    assert np.array_equal(model.gather(tau), tau[order])


def test_a_configuration_is_a_new_array():
    """The configuration of a vector never shares memory with it (callers may write)."""
    model = load("two_link_arm").model
    q = np.array([0.3, -0.5])
    config = model.configuration(q)
    config[0] = 9.0
    assert q[0] == 0.3
