"""Measured torques against the model's, accumulated by `Comparison`: RMS, residual and
its peak against numpy over the whole run, the share explained against its definition,
the friction fit against the b, c a synthetic run was made with, and the notes."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.description.load import load_description
from robodyn.dynamics.comparison import DISAGREE, Comparison
from robodyn.model import build_model


@pytest.fixture(scope="module")
def arm():  # type: ignore[no-untyped-def]
    """The two-link arm: joints shoulder and elbow."""
    return build_model(load_description("two_link_arm"))


def _run(rows: int = 400):  # type: ignore[no-untyped-def]
    """Times, velocities (two sines), a model torque and a measured one that differs from
    it by noise, for both joints."""
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 4.0, rows)
    qd = np.column_stack([np.sin(2 * t), 0.7 * np.cos(3 * t)])
    model = np.column_stack([3 * np.sin(t), np.cos(2 * t)])
    measured = model + rng.normal(0.0, 0.1, model.shape)
    return t, qd, model, measured


def _groups(comparison: Comparison) -> dict[str, np.ndarray]:
    return {c.key: c.values for g in comparison.groups() for c in g.columns}


def test_statistics_are_those_of_the_whole_run_whatever_the_chunks(arm):
    """Folded in three chunks, RMS τ_meas, RMS and peak residual and its time equal numpy's
    over the whole run; so does the share explained, 1 − ‖e‖² / ‖τ − mean τ‖²."""
    t, qd, model, measured = _run()
    comparison = Comparison(arm, np.array([True, True]))
    for part in np.array_split(np.arange(len(t)), 3):
        comparison.add(t[part], qd[part], model[part], model[part], measured[part])
    values = _groups(comparison)
    error = measured - model
    np.testing.assert_allclose(values["rms_measured"], np.sqrt((measured**2).mean(axis=0)),
                               rtol=1e-12)
    np.testing.assert_allclose(values["residual_rms"], np.sqrt((error**2).mean(axis=0)),
                               rtol=1e-12)
    np.testing.assert_array_equal(values["residual_peak"], np.abs(error).max(axis=0))
    np.testing.assert_array_equal(values["residual_peak_time"],
                                  t[np.abs(error).argmax(axis=0)])
    spread = ((measured - measured.mean(axis=0))**2).sum(axis=0)
    np.testing.assert_allclose(values["explained"], 1 - (error**2).sum(axis=0) / spread,
                               rtol=1e-9)
    assert comparison.count == len(t)


def test_an_unmeasured_joint_shows_no_numbers_and_no_fit(arm):
    """Only the shoulder measured: the elbow's comparison columns are NaN whatever its τ
    column holds, and its friction fit says "no measured torque"."""
    t, qd, model, measured = _run()
    measured[:, 1] = np.nan
    comparison = Comparison(arm, np.array([True, False]))
    comparison.add(t, qd, model, model, measured)
    values = _groups(comparison)
    for key in ("rms_measured", "residual_rms", "residual_peak", "residual_peak_time",
                "explained"):
        assert np.isfinite(values[key][0]) and np.isnan(values[key][1]), key
    fits = comparison.fits()
    assert fits[1].reason == "no measured torque" and fits[0].reason is None
    assert all("'elbow'" not in note for note in
               comparison.disagreement_notes() + comparison.fit_notes())


def test_explained_is_one_for_a_perfect_model_zero_for_the_mean_nan_for_a_constant(arm):
    """τ_model = τ_meas explains all (1); τ_model = mean(τ_meas) explains none (0); a
    constant τ_meas has no variance to explain (NaN)."""
    t, qd, _, measured = _run()
    measured[:, 1] = 2.5
    model = measured.copy()
    perfect = Comparison(arm, np.array([True, True]))
    perfect.add(t, qd, model, model, measured)
    share = perfect.explained()
    assert share[0] == pytest.approx(1.0, abs=1e-12) and np.isnan(share[1])
    mean = Comparison(arm, np.array([True, True]))
    mean.add(t, qd, np.full_like(measured, measured[:, 0].mean()), model, measured)
    assert mean.explained()[0] == pytest.approx(0.0, abs=1e-9)


def test_a_model_worse_than_the_mean_is_a_disagreement_note(arm):
    """A model of the opposite sign explains 1 − 4 = −3 of a zero-mean τ: a note naming
    the joint, 0 % and the share; a joint explained above DISAGREE gets none."""
    t = np.linspace(0.0, 2 * np.pi, 1000, endpoint=False)
    qd = np.column_stack([np.cos(t), np.sin(t)])
    measured = np.column_stack([np.sin(t), np.cos(t)])
    model = np.column_stack([-np.sin(t), 0.9 * np.cos(t)])
    comparison = Comparison(arm, np.array([True, True]))
    comparison.add(t, qd, model, model, measured)
    share = comparison.explained()
    assert share[0] == pytest.approx(-3.0, rel=1e-9)
    assert share[1] == pytest.approx(0.99, rel=1e-9) and share[1] > DISAGREE
    notes = comparison.disagreement_notes()
    assert len(notes) == 1
    assert notes[0].startswith("joint 'shoulder': the model and the data disagree: the "
                               "model explains 0% of the measured torque's variance "
                               "(explained -3 < 0.5)")


def test_the_friction_fit_finds_the_damping_and_friction_of_the_residual(arm):
    """τ_meas = τ_rigid + b·q̇ + c·sign(q̇) exactly (b, c = 0.3, 0.8 and 0.05, 0.2): the fit
    of τ_meas − τ_rigid gives them back, whatever τ_model (with friction) says."""
    t, qd, rigid, _ = _run(2000)
    b, c = np.array([0.3, 0.05]), np.array([0.8, 0.2])
    measured = rigid + b * qd + c * np.sign(qd)
    comparison = Comparison(arm, np.array([True, True]))
    comparison.add(t, qd, rigid + 1.0, rigid, measured)
    fits = comparison.fits()
    np.testing.assert_allclose([f.viscous for f in fits], b, rtol=1e-9)
    np.testing.assert_allclose([f.coulomb for f in fits], c, rtol=1e-9)
    values = _groups(comparison)
    np.testing.assert_allclose(values["viscous"], b, rtol=1e-9)
    np.testing.assert_allclose(values["residual_rms"], np.sqrt(
        ((measured - rigid - 1.0)**2).mean(axis=0)), rtol=1e-12)


def test_a_joint_that_barely_moves_has_no_fit_and_says_why(arm):
    """The elbow never moves faster than the fit's threshold: its fit has a reason, and
    `fit_notes` turns it into a note naming the joint."""
    t, qd, model, measured = _run()
    qd[:, 1] = 1e-4
    comparison = Comparison(arm, np.array([True, True]))
    comparison.add(t, qd, model, model, measured)
    notes = comparison.fit_notes()
    assert any(note.startswith("joint 'elbow': no friction fit: 0 samples move faster than")
               for note in notes)
    assert not any("'shoulder': no friction fit" in note for note in notes)
