"""identify's standard errors: the true values lie within ±2σ as often as a normal error
says, σ shrinks with the noise, values the runs cannot see say so, and the JSON carries
them."""

from __future__ import annotations

import json

import numpy as np
import pytest

import robodyn
from robodyn.identification.merge import inertial_of, link_parameters
from robodyn.render.identification import render_json, render_table
from support_identify import IR6, noisy_run, perturbed, truth_of

# A turntable (revolute about the vertical) carrying a radial slider (prismatic along x):
# the slider's mass is seen alone, through m r θ̇² and m r² θ̈, so a run determines it;
# the turntable's own mass moves no torque at all (it turns about a vertical axis).
POLAR = """<?xml version="1.0"?>
<robot name="polar">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0.1 0 0.05"/><mass value="4.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <link name="slider">
    <inertial><origin xyz="0.05 0 0"/><mass value="2.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="turn" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <joint name="reach" type="prismatic">
    <parent link="arm"/><child link="slider"/><origin xyz="0.3 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="200" velocity="3"/>
  </joint>
</robot>
"""
SEEDS = 20


def _slider_masses(folder, scale: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, list]:
    """Over SEEDS perturbed polar robots (masses ±30 %), each identified from a 20 s run
    with τ, q and q̇ noise times `scale`: the slider's true mass, estimate and σ, and
    the turntable's spreads."""
    robot = folder / "polar.urdf"
    robot.write_text(POLAR)
    true, estimate, sigma, arm = [], [], [], []
    for seed in range(SEEDS):
        rng = np.random.default_rng(seed)
        text = perturbed(POLAR, rng)
        truth = truth_of(text, rng)
        run = noisy_run(folder / f"run{seed}.csv", truth, rng, seconds=20, rate=100,
                        tau_noise=0.05 * scale, q_noise=1e-5 * scale, qd_noise=1e-3 * scale)
        found = robodyn.identify(str(robot), [str(run)])
        (truth_path := folder / f"truth{seed}.urdf").write_text(text)
        links = {link.name: link for link in robodyn.load(str(truth_path)).model.description.links}
        slider = next(v for v in found.links if v.name == "slider")
        assert slider.spread is not None and slider.spread.mass.determined[0]
        true.append(inertial_of(link_parameters(links["slider"])).mass)
        estimate.append(slider.mass[1])
        sigma.append(slider.spread.mass.error[0])
        arm.append(next(v for v in found.links if v.name == "arm").spread)
    return np.array(true), np.array(estimate), np.array(sigma), arm


@pytest.fixture(scope="module")
def noisy(tmp_path_factory):
    """The polar robots identified at the tests' usual noise."""
    return _slider_masses(tmp_path_factory.mktemp("polar"), 1.0)


def test_true_mass_within_two_sigma_about_95_percent(noisy):
    """Over 20 seeds the slider's true mass lies within ±2σ of the estimate in at least
    80 % of the runs (95 % for a right σ), and not all within ±0.5σ (σ not inflated)."""
    true, estimate, sigma, _ = noisy
    z = (estimate - true) / sigma
    assert np.mean(np.abs(z) < 2) >= 0.8, z
    assert np.mean(np.abs(z) < 0.5) < 0.9, z


def test_sigma_shrinks_with_the_noise(noisy, tmp_path):
    """A quarter of the noise gives under 0.6× the standard error, and the truth is still
    within ±2σ in at least 80 % of the runs."""
    true, estimate, sigma, _ = _slider_masses(tmp_path, 0.25)
    assert np.median(sigma) < 0.6 * np.median(noisy[2]), (sigma, noisy[2])
    assert np.mean(np.abs(estimate - true) / sigma < 2) >= 0.8


def test_a_mass_no_torque_sees_is_kept_from_the_prior(noisy):
    """The turntable's mass moves no torque: not determined, with the prior's spread (its
    URDF mass, 4 kg), never a small error."""
    for spread in noisy[3]:
        assert not spread.mass.determined[0]
        assert spread.mass.error[0] == pytest.approx(4.0, rel=0.05)


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    """A perturbed ir6 identified from one noisy run."""
    folder = tmp_path_factory.mktemp("ir6")
    rng = np.random.default_rng(4)
    truth = truth_of(perturbed(IR6.read_text(), rng), rng)
    run = noisy_run(folder / "fit.csv", truth, rng, seconds=25, rate=100)
    return robodyn.identify("ir6", [str(run)])


def test_revolute_chain_masses_are_not_determined(arm):
    """A revolute chain's link masses appear only combined with the previous link's
    moments (base parameters): every one is 'kept from the prior'; the summary says so."""
    assert all(v.spread is not None and not v.spread.mass.determined[0] for v in arm.links)
    assert "kept from the prior" in render_table(arm)


def test_json_carries_the_standard_errors(arm):
    """Each link has standard_error and determined for mass (a number), com and principal
    (three each); each joint for viscous, coulomb, armature, offset; all finite, ≥ 0."""
    data = json.loads(render_json(arm))
    for link in data["links"]:
        errors, determined = link["standard_error"], link["determined"]
        assert isinstance(errors["mass"], float) and isinstance(determined["mass"], bool)
        assert len(errors["com"]) == len(determined["com"]) == 3
        assert len(errors["principal"]) == len(determined["principal"]) == 3
        assert all(e >= 0 for e in [errors["mass"], *errors["com"], *errors["principal"]])
        assert len(link["mass"]) == 2 and len(link["com"]) == 2
    for joint in data["joints"]:
        for kind in ("viscous", "coulomb", "armature", "offset"):
            assert joint["standard_error"][kind] >= 0
            assert isinstance(joint["determined"][kind], bool)
    assert any(j["determined"]["coulomb"] for j in data["joints"])


def test_an_undetermined_value_that_moved_is_not_called_kept(arm):
    """A value the runs do not determine alone but the fit moved (its share of a
    combination they determine) is labelled so, never "kept from the prior"; one that
    kept the URDF's value is labelled kept."""
    from robodyn.render.identification import KEPT, MOVED, summary_tables

    rows = {row[0]: row for title, rows, _ in summary_tables(arm) if "link" in title.lower()
            for row in rows}
    labels = []
    for link in arm.links:
        old, new = link.mass
        cell = rows[link.name][1]
        if link.spread is not None and not link.spread.mass.determined[0]:
            moved = f"{old:.4g}" != f"{new:.4g}"
            assert (MOVED in cell) == moved and (KEPT in cell) == (not moved), cell
            labels.append(moved)
    assert labels and any(labels)  # ir6's revolute chain moves some undetermined masses
