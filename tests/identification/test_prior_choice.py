"""The prior's strength λ chosen by the error on a validation split of the fitting data
(identification/fit.py's `choose_prior`), and said in the summary."""

from __future__ import annotations

import json

import numpy as np
import pytest

import robodyn
from robodyn.calc.loading import load
from robodyn.identification import fit
from robodyn.identification.regressor import layout, prior_parameters, regressor
from robodyn.render.identification import RENDERERS
from support_identify import IR6, Truth, noisy_run, perturbed, truth_of

IR6_DAMPING = np.array([0.4, 0.4, 0.3, 0.1, 0.1, 0.1])  # ir6.urdf's <dynamics>
IR6_FRICTION = np.array([2.0, 2.0, 1.5, 0.5, 0.5, 0.5])


@pytest.fixture(scope="module")
def badly_wrong(tmp_path_factory):
    """ir6's URDF against a robot perturbed twice over (masses up to ±70 %, COMs ±4 cm),
    with friction, rotor inertia and offsets it does not have: a well-excited run."""
    rng = np.random.default_rng(7)
    text = perturbed(perturbed(IR6.read_text(), rng), rng)
    truth = truth_of(text, rng)
    run = noisy_run(tmp_path_factory.mktemp("weak") / "run.csv", truth, rng, seconds=30,
                    rate=100)
    return robodyn.identify(str(IR6), [str(run)])


@pytest.fixture(scope="module")
def right_prior(tmp_path_factory):
    """ir6's URDF is the robot (its friction included, no rotor inertia, no offsets);
    a short run with torque noise 0.3 N·m."""
    rng = np.random.default_rng(8)
    text = IR6.read_text()
    joints = truth_of(text, rng).joints
    truth = Truth(text, joints, IR6_DAMPING, IR6_FRICTION, np.zeros(6), np.zeros(6))
    run = noisy_run(tmp_path_factory.mktemp("strong") / "run.csv", truth, rng, seconds=20,
                    rate=50, tau_noise=0.3)
    return robodyn.identify(str(IR6), [str(run)], offsets=False)


def test_a_badly_wrong_urdf_gets_a_weak_prior(badly_wrong):
    """URDF far from the robot, rich run: λ is in the weaker half of the grid, and the
    strongest λ's validation error is several times the chosen one's."""
    found = badly_wrong
    assert len(found.prior_grid) == fit.GRID_SIZE
    assert found.prior_weight <= found.prior_grid[2]
    chosen = found.prior_errors[found.prior_grid.index(found.prior_weight)]
    assert found.prior_errors[-1] > 3 * chosen
    assert np.all(found.holdout.rms_after < 0.3 * found.holdout.rms_before)


def test_a_right_urdf_and_blind_parameters_get_a_strong_prior(right_prior):
    """URDF equal to the robot, noisy run: the strongest λ of the grid is chosen, and a
    parameter the torques cannot see (the first link's mass: its joint's axis is
    vertical) keeps its URDF value."""
    found = right_prior
    assert found.prior_weight == found.prior_grid[-1]
    model = load("ir6").model
    where = layout(model, offsets=False)
    prior = prior_parameters(model, where)
    column = where.names.index(f"m:{where.links[0]}")
    assert found.x[column] == pytest.approx(prior[column], rel=1e-6)


def test_unseen_parameter_keeps_its_prior_at_every_weight():
    """A column of zeros (no data about it) keeps its prior exactly for every λ of the
    grid, and a weak prior lets the data move a seen parameter to its least squares."""
    model = load("ir6").model
    where = layout(model, offsets=False)
    prior = prior_parameters(model, where)
    rng = np.random.default_rng(3)
    n = len(model.joints)
    q, qd, qdd = (rng.uniform(-1, 1, (200, n)) for _ in range(3))
    Y = regressor(model, where, q, qd, qdd)
    truth = prior.copy()
    truth[where.joint_column("viscous", 1)] *= 3.0
    tau = Y @ truth
    rows = Y.reshape(-1, where.size) / 0.01
    normal = (rows.T @ rows, rows.T @ (tau.ravel() / 0.01), float((tau.ravel() / 0.01) @
                                                                  (tau.ravel() / 0.01)))
    scale = np.maximum(np.abs(prior), 0.05)
    carried = np.zeros((len(where.bodies), 10))
    problem = fit.ConsistentProblem(prior, scale, carried, where)
    blind = where.names.index(f"m:{where.links[0]}")
    for weight in fit.prior_grid(normal, scale):
        x = problem.solve(normal, weight).x
        assert x[blind] == pytest.approx(prior[blind], rel=1e-6)
    weak = problem.solve(normal, 1e-6).x
    seen = where.joint_column("viscous", 1)
    assert weak[seen] == pytest.approx(truth[seen], rel=1e-4)


def test_the_summary_says_lambda_the_grid_and_the_rule(badly_wrong):
    """Table, Markdown and JSON name the λ chosen, the grid and how it was chosen."""
    found = badly_wrong
    data = json.loads(RENDERERS["json"](found))
    assert data["prior"]["weight"] == found.prior_weight
    assert data["prior"]["grid"] == list(found.prior_grid)
    assert len(data["prior"]["validation_errors"]) == fit.GRID_SIZE
    assert "validation split of the fitting data" in data["prior"]["rule"]
    for fmt in ("table", "md"):
        text = RENDERERS[fmt](found)
        assert f"λ = {found.prior_weight:g}" in text
        assert "one standard error" in text and "held-out part stays unseen" in text
