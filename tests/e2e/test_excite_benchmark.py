"""benchmarks/excite.py is honest: its hand-written script evaluates robodyn's own family,
regressor and criterion, and it keeps its limits. Nothing here is timed."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.identification.excitation import Fourier, Regressor

from support import benchmark, sample


@pytest.mark.parametrize("robot_name", ["scara", "two_link_arm"])
def test_the_scripts_family_regressor_and_kappa_are_robodyns(robot_name, rng):
    """On the same coefficients: the script's q, q̇, q̈ are robodyn's family's, its stacked
    regressor is robodyn's (inertial, rotor, viscous, Coulomb columns), and its κ on
    robodyn's base columns is robodyn's, to 1e-12 (a prismatic and revolute arm)."""
    script = benchmark("excite")
    robot = robodyn.load(robot_name)
    model = robot.model.model
    assert model.nq == model.nv == len(robot.model.joints)  # the script's assumption
    family = Fourier(harmonics=4, base_frequency=0.2, duration=5.0)
    t = np.arange(60) * family.duration / 60
    x = 0.3 * rng.standard_normal((model.nv, family.size))
    mine = family.states(x, t)
    P, V, A = script.basis(t, family.harmonics, family.base_frequency)
    for theirs, ours in zip((P @ x.T, V @ x.T, A @ x.T), mine, strict=True):
        assert np.allclose(theirs, ours, rtol=0, atol=1e-12)
    regressor = Regressor(robot.model)
    W = regressor.stacked(*mine)
    columns = regressor.choose_columns(W)
    theirs = script.regressor(model, model.createData(), *mine)
    assert np.allclose(theirs, W, rtol=0, atol=1e-12 * np.abs(W).max())
    assert script.kappa(theirs[:, columns]) == pytest.approx(regressor.condition(*mine),
                                                              rel=1e-12)


def test_the_script_keeps_its_limits_on_its_samples(tmp_path, monkeypatch):
    """The hand-written optimisation (scara, its duration shortened to 2 s) writes 201 rows
    starting at rest, within the position and velocity limits less 10 % on every row that
    is one of its samples (every second row: 50 samples a second, rows at 100 Hz), with a
    finite κ."""
    script = benchmark("excite")
    monkeypatch.setattr(script, "DURATION", 2.0)
    out = tmp_path / "h.csv"
    kappa = script.hand_written(str(sample("scara")), str(out))
    model = robodyn.load("scara").model.model
    table = np.loadtxt(out, delimiter=",")
    n = model.nv
    q, qd = table[::2, 1:1 + n], table[::2, 1 + n:1 + 2 * n]
    middle = (model.lowerPositionLimit + model.upperPositionLimit) / 2
    half = 0.9 * (model.upperPositionLimit - model.lowerPositionLimit) / 2
    assert len(table) == 201 and np.abs(table[0, 1 + n:]).max() < 1e-12
    assert np.all(np.abs(q - middle) <= half + 1e-9)
    assert np.all(np.abs(qd) <= 0.9 * model.velocityLimit + 1e-9)
    assert np.isfinite(kappa) and kappa >= 1
