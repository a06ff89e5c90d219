"""identify on runs that hold a joint (not logged): the held joint's own parameters,
and its mimic follower's, are in no base parameter; the condition number is finite."""

from __future__ import annotations

import numpy as np

from robodyn.calc.identify import identify
from robodyn.calc.loading import load
from robodyn.identification.regressor import layout, regressor
from support_identify import IR6, held_run, truth_of

from support import corpus_urdf

OWN = ("viscous", "coulomb", "armature", "offset")


def _run_rank(robot: str, run_q: np.ndarray, run_qd: np.ndarray, run_qdd: np.ndarray,
              measured: np.ndarray) -> int:
    """The numerical rank of the run's own regressor (measured joints' rows, columns
    normalised), by SVD: how many combinations its torques can determine."""
    model = load(robot).model
    where = layout(model)
    Y = regressor(model, where, run_q, run_qd, run_qdd)[:, measured, :]
    Y = Y.reshape(-1, where.size)
    norms = np.linalg.norm(Y, axis=0)
    Y = Y / np.where(norms > 1e-9 * norms.max(), norms, 1.0)
    Y[:, norms <= 1e-9 * norms.max()] = 0.0
    values = np.linalg.svd(Y, compute_uv=False)
    return int(np.sum(values > 1e-8 * values[0]))


def _check(found, held_names: set[str], rank: int) -> None:
    """The held joints' own columns in no base parameter, as many base parameters as the
    run's rank, a finite condition number, no noise claimed for a held joint."""
    words = " ".join(b.words for b in found.base)
    for name in held_names:
        for kind in OWN:
            assert f"{kind}:{name}" not in words.split(), (kind, name)
    assert len(found.base) == rank
    assert np.isfinite(found.condition)
    assert all(np.isfinite(b.standard_error) for b in found.base if b.determined)
    for value in found.joint_values:
        assert np.isnan(value.noise) == (value.name in held_names), value.name
        if value.name in held_names:
            assert value.spread is not None
            assert not any(value.spread.viscous.determined + value.spread.armature.determined)


def test_a_held_joint_is_in_no_base_parameter(tmp_path, rng):
    """ir6 with wrist_3 held at 0 and not logged: wrist_3's friction, armature and
    offset are in no base parameter; the base count is the rank of the run's own
    regressor; the condition number is finite; wrist_3 has no noise σ."""
    truth = truth_of(IR6.read_text(), rng)
    run = held_run(tmp_path / "run.csv", truth, rng, {"wrist_3"})
    found = identify(str(IR6), [str(run)], smooth=0.05)
    data = np.genfromtxt(run, delimiter=",", names=True)
    q = np.zeros((len(data), 6))
    qd = np.zeros_like(q)
    for j, name in enumerate(truth.joints[:5]):
        q[:, j], qd[:, j] = data[f"q_{name}"], data[f"qd_{name}"]
    qdd = np.gradient(qd, data["t"], axis=0)  # any q̈ that excites: only the rank counts
    measured = np.array([name != "wrist_3" for name in truth.joints])
    cut = round(len(q) * 0.7)
    rank = _run_rank(str(IR6), q[:cut], qd[:cut], qdd[:cut], measured)
    _check(found, {"wrist_3"}, rank)


def test_a_held_mimic_pair_is_in_no_base_parameter(tmp_path, rng):
    """panda with its fingers (finger_joint2 a mimic follower of finger_joint1) held at
    0 and not logged: neither finger joint's friction, armature or offset is in a base
    parameter; the condition number is finite; the finger has no noise σ."""
    source = corpus_urdf("panda_description/urdf/panda.urdf")
    text = source.read_text().replace("package://example-robot-data/robots/panda_description",
                                      str(source.parent.parent))
    urdf = tmp_path / "panda.urdf"
    urdf.write_text(text)
    truth = truth_of(text, rng)
    assert truth.joints[-2:] == ["panda_finger_joint1", "panda_finger_joint2"]
    fingers = {"panda_finger_joint1", "panda_finger_joint2"}
    centre = np.array([0, 0, 0, -1.6, 0, 1.8, 0, 0, 0])
    run = held_run(tmp_path / "run.csv", truth, rng, fingers, seconds=15.0, centre=centre)
    found = identify(str(urdf), [str(run)], smooth=0.05)
    words = " ".join(b.words for b in found.base).split()
    assert not any(w.split(":")[0] in OWN and w.split(":", 1)[1] in fingers for w in words
                   if ":" in w)
    assert np.isfinite(found.condition)
    noise = {v.name: v.noise for v in found.joint_values}
    assert np.isnan(noise["panda_finger_joint1"])
    assert all(np.isfinite(v) for k, v in noise.items() if k not in fingers)



def test_a_joint_without_measured_torque_is_in_no_base_parameter(tmp_path, rng):
    """ir6 whose wrist_3 moves but has no tau_ column: its friction, armature and offset
    (seen only in its own rows) are in no base parameter; the base count is the rank of
    the run's regressor on the measured rows; no noise σ for wrist_3."""
    truth = truth_of(IR6.read_text(), rng)
    full = held_run(tmp_path / "full.csv", truth, rng, set())
    data = np.genfromtxt(full, delimiter=",", names=True)
    names = [n for n in data.dtype.names if n != "tau_wrist_3"]
    run = tmp_path / "run.csv"
    np.savetxt(run, np.column_stack([data[n] for n in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.10g")
    found = identify(str(IR6), [str(run)], smooth=0.05)
    q = np.column_stack([data[f"q_{n}"] for n in truth.joints])
    qd = np.column_stack([data[f"qd_{n}"] for n in truth.joints])
    qdd = np.gradient(qd, data["t"], axis=0)
    measured = np.array([name != "wrist_3" for name in truth.joints])
    cut = round(len(q) * 0.7)
    _check(found, {"wrist_3"}, _run_rank(str(IR6), q[:cut], qd[:cut], qdd[:cut], measured))
