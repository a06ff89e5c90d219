"""identify on synthetic runs of a perturbed ir6: the truth recovered, bodies physical,
fixed links written back by the rule, bad runs refused with nothing written."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.calc.loading import load
from robodyn.errors import InputError
from robodyn.identification.merge import link_parameters, pseudo_inertia
from robodyn.identification.regressor import layout, regressor
from support_identify import IR6, ROBOTS, multisine, noisy_run, perturbed, truth_of, write_run

TAU_NOISE = 0.05


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """A perturbed ir6 whose fixed tool0 carries 0.8 kg, two noisy runs of it, the fit."""
    rng = np.random.default_rng(21)
    folder = tmp_path_factory.mktemp("identify")
    text = perturbed(IR6.read_text(), rng, fixed_tool=0.8)
    truth = truth_of(text, rng)
    start = IR6.read_text().replace('<link name="tool0"/>', '<link name="tool0">'
                                    '<inertial><origin xyz="0.01 0 0.05"/><mass value="0.8"/>'
                                    '<inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0"'
                                    ' izz="0.001"/></inertial></link>')
    assert start != IR6.read_text()
    robot = folder / "arm.urdf"
    robot.write_text(start)
    fit = noisy_run(folder / "fit.csv", truth, rng, seconds=30, rate=100, tau_noise=TAU_NOISE)
    check = noisy_run(folder / "check.csv", truth, rng, seconds=10, rate=100,
                      tau_noise=TAU_NOISE)
    found = robodyn.identify(str(robot), [str(fit)], validate=str(check),
                             output=str(folder / "new.urdf"),
                             rotors_output=str(folder / "new.toml"))
    return folder, truth, found


def test_unseen_torques_match_the_truth_within_the_noise(case):
    """On an unseen noise-free trajectory the identified model's τ is within the τ noise
    of the truth's on every joint (the URDF's is over 3× off)."""
    folder, truth, found = case
    model = load(str(folder / "arm.urdf")).model
    _, q, qd, qdd = multisine(6, 8, 50, np.random.default_rng(5))
    predicted = regressor(model, layout(model), q, qd, qdd) @ found.x
    error = np.sqrt(np.mean((predicted - truth.torques(q, qd, qdd)) ** 2, axis=0))
    assert np.all(error < TAU_NOISE), error
    assert np.all(found.holdout.rms_before > 3 * TAU_NOISE)


def test_written_model_is_physical_and_reproduces_the_fit(case):
    """Every link of NEW.urdf has a positive definite pseudo-inertia; NEW.urdf with
    NEW.toml gives the identified torques; tool0 keeps its URDF inertial (the rule)."""
    folder, _, found = case
    new = load(str(folder / "new.urdf"), rotors=str(folder / "new.toml"))
    for link in new.model.description.links:
        if link.inertial is not None:
            assert np.linalg.eigvalsh(pseudo_inertia(link_parameters(link)))[0] > 0, link.name
    tool = next(li for li in new.model.description.links if li.name == "tool0")
    assert tool.inertial.mass == 0.8 and tool.inertial.origin.xyz == (0.01, 0.0, 0.05)
    _, q, qd, qdd = multisine(6, 2, 50, np.random.default_rng(6))
    qd[qd == 0] = 1e-9
    ours = np.array([new.inverse(q=q[i], qd=qd[i], qdd=qdd[i])["tau"] for i in range(len(q))])
    old = load(str(folder / "arm.urdf")).model
    expected = regressor(old, layout(old), q, qd, qdd) @ found.x
    assert np.allclose(ours, expected, atol=1e-6)
    text = (folder / "new.urdf").read_text()
    assert text.count("\n") == (folder / "arm.urdf").read_text().count("\n")
    assert "<!-- ir6: a 6-axis" in text


def test_every_armature_and_friction_nonnegative(case):
    """The consistent fit's armature, damping and Coulomb friction are all ≥ 0."""
    _, _, found = case
    for values in found.joint_values:
        assert values.viscous[1] >= 0 and values.coulomb[1] >= 0 and values.armature[1] >= 0


def _run_of(tmp_path, name, tau_change):
    """A short ir6 run of the URDF's own model with its τ changed by `tau_change`."""
    rng = np.random.default_rng(3)
    truth = truth_of(IR6.read_text(), rng)
    t, q, qd, qdd = multisine(6, 20, 50, rng)
    tau = truth.torques(q, qd, qdd) + rng.normal(0, 0.05, q.shape)
    tau_change(tau, q)
    return write_run(tmp_path / name, truth.joints, t, q, qd, tau)


@pytest.mark.parametrize(("change", "words"), [
    (lambda tau, q: tau.__setitem__((5, 2), np.nan), "data row 6, column 'tau_elbow'"),
    (lambda tau, q: tau.__setitem__((slice(None), 1), 3.0), "tau_shoulder_lift: the measured "
                                                            "torque is constant"),
    (lambda tau, q: np.clip(tau, -1.0, 1.0, out=tau), "saturated"),
    (lambda tau, q: q.__setitem__((slice(None), 3), 0.2), "wrist_1 barely move"),
])
def test_bad_runs_are_refused_and_nothing_is_written(tmp_path, change, words):
    """NaN, constant, saturated torques and a joint that does not move: an error naming
    it, and no output file."""
    run = _run_of(tmp_path, "bad.csv", change)
    with pytest.raises(InputError, match=words.replace("(", r"\(")):
        robodyn.identify("ir6", [str(run)], output=str(tmp_path / "new.urdf"),
                         rotors_output=str(tmp_path / "new.toml"))
    assert not (tmp_path / "new.urdf").exists() and not (tmp_path / "new.toml").exists()


def test_a_quantized_torque_column_is_not_taken_for_saturated(tmp_path):
    """Torques logged at 0.05 N·m resolution dwell on their top level at every peak (here
    over 1 % of samples), about as often as on the level below: fitted; the same run
    clipped 0.4 N·m below a joint's peak piles up at the clip: refused as saturated."""
    rng = np.random.default_rng(3)
    truth = truth_of(IR6.read_text(), rng)
    t, q, qd, qdd = multisine(6, 20, 50, rng)
    tau = np.round((truth.torques(q, qd, qdd) + rng.normal(0, 0.005, q.shape)) / 0.05) * 0.05
    assert np.mean(tau[:, 4] == tau[:, 4].max()) > 0.01  # over the share the rule allows
    run = write_run(tmp_path / "quantized.csv", truth.joints, t, q, qd, tau)
    found = robodyn.identify("ir6", [str(run)])
    assert np.nanmax(found.holdout.rms_after) < 0.05  # the quantization's 0.05/√12 ≈ 0.014
    tau[:, 4] = np.minimum(tau[:, 4], tau[:, 4].max() - 0.4)
    clipped = write_run(tmp_path / "clipped.csv", truth.joints, t, q, qd, tau)
    with pytest.raises(InputError, match="tau_wrist_2: saturated"):
        robodyn.identify("ir6", [str(clipped)])


def test_a_legged_robot_is_fitted_fixed_at_its_root_and_the_summary_says_so(tmp_path):
    """quadruped (no world joint, links named as feet) is identified with its trunk fixed,
    as on a test stand: the notes say so, and that a run while it stands or walks cannot
    be fitted; not inverse's advice of --base floating, which identify refuses."""
    rng = np.random.default_rng(5)
    robot = ROBOTS / "quadruped.urdf"
    truth = truth_of(perturbed(robot.read_text(), rng), rng)
    run = noisy_run(tmp_path / "stand.csv", truth, rng, seconds=20, rate=100)
    found = robodyn.identify(str(robot), [str(run)])
    said = [n for n in found.notes if "looks legged or wheeled" in n]
    assert len(said) == 1 and "its root link 'trunk' fixed to the world" in said[0]
    assert "stands or walks" in said[0] and "--base floating" not in said[0]


def _without(run: Path, column: str, path: Path) -> Path:
    """A copy of a CSV run at `path` without one of its columns."""
    lines = [line.split(",") for line in run.read_text().splitlines()]
    drop = lines[0].index(column)
    path.write_text("\n".join(",".join(c for i, c in enumerate(line) if i != drop)
                              for line in lines) + "\n")
    return path


def test_a_validation_run_without_a_joints_torque_leaves_the_fit_its_torque(tmp_path):
    """--validate RUN3 whose log lacks tau_elbow: the fit still uses the elbow torque its
    own run measured (the elbow's friction found as with a full RUN3, not kept at the
    URDF's), and only the held-out residual of the elbow is left blank."""
    rng = np.random.default_rng(8)
    truth = truth_of(perturbed(IR6.read_text(), rng), rng)
    fit = noisy_run(tmp_path / "fit.csv", truth, rng, seconds=30, rate=100)
    check = noisy_run(tmp_path / "check.csv", truth, rng, seconds=10, rate=100)
    partial = _without(check, "tau_elbow", tmp_path / "partial.csv")
    full = robodyn.identify("ir6", [str(fit)], validate=str(check))
    found = robodyn.identify("ir6", [str(fit)], validate=str(partial))
    elbow = 2
    assert found.joint_values[elbow].viscous == full.joint_values[elbow].viscous
    assert abs(found.joint_values[elbow].viscous[1] - truth.damping[elbow]) < 0.05
    assert np.isfinite(found.fit.rms_after[elbow]) and np.isnan(found.holdout.rms_after[elbow])
    np.testing.assert_array_equal(np.delete(found.holdout.rms_after, elbow),
                                  np.delete(full.holdout.rms_after, elbow))


def test_a_fit_run_without_a_joints_torque_leaves_the_others_runs_of_it(tmp_path):
    """Two fit runs, the second logged without tau_elbow: the elbow's torque of the first
    run still enters the fit (its damping found near the truth, not kept at the URDF's),
    every row of the second run still fits the other joints, and the fit's residuals of
    the elbow are over the first run's samples only."""
    rng = np.random.default_rng(9)
    truth = truth_of(perturbed(IR6.read_text(), rng), rng)
    first = noisy_run(tmp_path / "a.csv", truth, rng, seconds=20, rate=100)
    second = noisy_run(tmp_path / "b.csv", truth, rng, seconds=20, rate=100)
    check = noisy_run(tmp_path / "check.csv", truth, rng, seconds=10, rate=100)
    partial = _without(second, "tau_elbow", tmp_path / "b_partial.csv")
    found = robodyn.identify("ir6", [str(first), str(partial)], validate=str(check))
    elbow = 2
    prior, fitted = found.joint_values[elbow].viscous
    assert abs(fitted - truth.damping[elbow]) < 0.05 < abs(prior - truth.damping[elbow])
    assert np.all(np.isfinite(found.holdout.rms_after))
    noise = 0.05  # noisy_run's torque noise [N·m]
    assert np.all(found.holdout.rms_after < 3 * noise), found.holdout.rms_after
    alone = robodyn.identify("ir6", [str(first)], validate=str(check))
    assert abs(found.fit.rms_after[elbow] - alone.fit.rms_after[elbow]) < 0.2 * noise


def test_too_short_run_names_excite(tmp_path):
    """A run of a few samples is refused with `robodyn excite` as the way out."""
    run = _run_of(tmp_path, "short.csv", lambda tau, q: None)
    lines = run.read_text().splitlines()[:12]
    run.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match="excite"):
        robodyn.identify("ir6", [str(run)])


def test_a_run_of_another_robot_is_refused(tmp_path):
    """A run whose joints are the pendulum's, fitted to ir6: an error, nothing written."""
    t = np.arange(0, 5, 0.01)
    write_run(tmp_path / "pend.csv", ["pivot"], t, np.sin(t)[:, None], np.cos(t)[:, None],
              np.sin(t)[:, None])
    with pytest.raises(InputError):
        robodyn.identify("ir6", [str(tmp_path / "pend.csv")], output=str(tmp_path / "n.urdf"))
    assert not (tmp_path / "n.urdf").exists()


def test_output_over_an_input_is_refused(tmp_path):
    """--output naming the run itself is refused before any work."""
    run = _run_of(tmp_path, "run.csv", lambda tau, q: None)
    before = run.read_bytes()
    with pytest.raises(InputError):
        robodyn.identify("ir6", [str(run)], output=str(run))
    assert run.read_bytes() == before


def test_an_inaccurate_sdp_solution_is_a_note_not_a_warning(tmp_path, rng, monkeypatch):
    """Clarabel failing and SCS stopped early (cvxpy's 'Solution may be inaccurate'): the
    fit goes on by SCS, the summary's notes say so once, and no warning escapes."""
    import warnings

    import clarabel
    import cvxpy

    def failing(*args, **kwargs):
        raise RuntimeError("Clarabel forced to fail by the test")

    solve = cvxpy.Problem.solve

    def early(self, *args, **kwargs):
        return solve(self, *args, max_iters=30, **kwargs)

    monkeypatch.setattr(clarabel, "DefaultSolver", failing)
    monkeypatch.setattr(cvxpy.Problem, "solve", early)
    run = noisy_run(tmp_path / "run.csv", truth_of(IR6.read_text(), rng), rng, seconds=10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        found = robodyn.identify(str(IR6), [str(run)])
    assert found.solver == "SCS"
    said = [n for n in found.notes if n.startswith("the SDP solver reports an inaccurate "
                                                   "solution: SCS: Solution may be inaccurate")]
    assert len(said) == 1, found.notes
    assert f"{found.prior_weight:g}" in said[0]


def test_holdout_and_validate_together_are_refused(tmp_path):
    """--validate RUN3 says what is held out, so a --holdout beside it (silently ignored
    before) is an OptionError (the command line's exit 2), with nothing written."""
    from robodyn.errors import OptionError

    run = _run_of(tmp_path, "fit.csv", lambda tau, q: None)
    with pytest.raises(OptionError, match="--holdout and --validate"):
        robodyn.identify("ir6", [str(run)], validate=str(run), holdout="20%",
                         output=str(tmp_path / "new.urdf"))
    assert not (tmp_path / "new.urdf").exists()


def test_the_notes_say_what_was_derived_and_what_was_recorded(tmp_path):
    """A run with q̇ columns has its q̈ derived (the note names how, and how many
    columns); the same run with q̈ columns too derives nothing, and the note says the
    rates are as recorded instead of naming a method that did not run."""
    rng = np.random.default_rng(5)
    truth = truth_of(IR6.read_text(), rng)
    t, q, qd, qdd = multisine(6, 20, 50, rng)
    tau = truth.torques(q, qd, qdd)
    derived = write_run(tmp_path / "d.csv", truth.joints, t, q, qd, tau)
    lines = derived.read_text().splitlines()
    lines[0] += "," + ",".join(f"qdd_{j}" for j in truth.joints)
    lines[1:] = [line + "," + ",".join(f"{v:.10g}" for v in row)
                 for line, row in zip(lines[1:], qdd, strict=True)]
    recorded = tmp_path / "r.csv"
    recorded.write_text("\n".join(lines) + "\n")
    note = [n for n in robodyn.identify("ir6", [str(derived)]).notes if "samples" in n]
    assert len(note) == 1 and "derived from q(t) by" in note[0] and "6 columns" in note[0]
    note = [n for n in robodyn.identify("ir6", [str(recorded)]).notes if "samples" in n]
    assert len(note) == 1 and note[0].endswith("q̇ and q̈ as recorded"), note
