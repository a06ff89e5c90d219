"""benchmarks/identify.py is honest: its hand-written baseline computes robodyn's own
unconstrained fit, and the script runs (--quick, no FIGAROH). Nothing here is timed."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.calc.identify import identify
from robodyn.cli import cli
from robodyn.identification import base as bases
from support_identify import IR6, noisy_run, truth_of

from support import benchmark

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "identify.py"


def test_hand_written_baseline_is_robodyns_weighted_least_squares(tmp_path, rng,
                                                                  monkeypatch):
    """On a small noisy ir6 run, the baseline's WLS parameters, mapped onto robodyn's
    base set, equal robodyn's WLS base estimate within 1e-8 relative, and its per-joint
    noise robodyn's."""
    text = IR6.read_text()
    truth = truth_of(text, rng)
    run = noisy_run(tmp_path / "run.csv", truth, rng, seconds=20.0)
    seen: dict[str, list] = {"structure": [], "determine": []}
    structure, determine = bases.structure, bases.determine

    def spy_structure(*args, **kwargs):
        seen["structure"].append(structure(*args, **kwargs))
        return seen["structure"][-1]

    def spy_determine(*args, **kwargs):
        seen["determine"].append(determine(*args, **kwargs))
        return seen["determine"][-1]

    monkeypatch.setattr(bases, "structure", spy_structure)
    monkeypatch.setattr(bases, "determine", spy_determine)
    found = identify(str(IR6), [str(run)], smooth=0.05)
    base_set, wls = seen["structure"][-1], seen["determine"][-1]
    mine = benchmark("identify").hand_written(str(IR6), str(run), 0.05)
    theirs = base_set.values(mine["x"])
    error = np.abs(theirs - wls.estimate) / np.maximum(np.abs(wls.estimate),
                                                       wls.standard_error)
    assert error.max() < 1e-8
    noise = np.array([j.noise for j in found.joint_values])
    assert np.allclose(mine["noise"], noise, rtol=1e-8)


def test_quick_mode_runs_without_figaroh(tmp_path):
    """`benchmarks/identify.py --quick` runs to its ratio and accuracy table, saying in
    one line that FIGAROH is skipped."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(SCRIPT.parents[1] / "src"), os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run([sys.executable, str(SCRIPT), "--quick", "--figaroh-python",
                           str(tmp_path / "absent")], capture_output=True, text=True,
                          env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert sum("FIGAROH skipped" in line for line in lines) == 1
    assert any("ratio robodyn / hand-written" in line for line in lines)
    robodyn = [line for line in lines if line.strip().startswith("robodyn  ")][-1]
    errors = [float(v) for v in robodyn.split()[1:8]]
    assert len(errors) == 7 and max(errors) < 0.2


def test_the_window_given_to_the_others_is_the_one_robodyn_chose(tmp_path, rng):
    """The benchmark reads robodyn's chosen q̈ window from the note identify writes today
    (it once fell back to 50 ms in silence when the note's wording changed, so the
    other fits got another q̈ than robodyn's on the real run), and stops when no note
    names it."""
    text = IR6.read_text()
    run = noisy_run(tmp_path / "run.csv", truth_of(text, rng), rng, seconds=20.0)
    summary = tmp_path / "summary.json"
    done = CliRunner().invoke(cli, ["identify", str(IR6), "--trajectory", str(run),
                                    "--summary", str(summary)])
    assert done.exit_code == 0, done.output
    notes = json.loads(summary.read_text())["notes"]
    said = [float(m.group(1)) for n in notes
            for m in [re.search(r"\(([0-9.]+) ms window", n)] if m]
    assert len(said) == 1
    assert benchmark("identify").chosen_window(summary) == pytest.approx(said[0] * 1e-3)
    summary.write_text(json.dumps({"notes": ["no derivatives here"]}))
    with pytest.raises(SystemExit, match="no note names the window"):
        benchmark("identify").chosen_window(summary)


@pytest.mark.parametrize("samples", [31, 51])
def test_numpy_savitzky_golay_is_scipys(samples):
    """The baseline's numpy Savitzky–Golay derivative equals scipy's savgol_filter
    (deriv=1, mode="interp") to rounding."""
    from scipy.signal import savgol_filter

    y = np.random.default_rng(samples).normal(size=(400, 3)).cumsum(axis=0)
    ours = benchmark("identify").savgol_rate(y, samples, 0.005)
    scipy = savgol_filter(y, samples, 4, deriv=1, delta=0.005, axis=0, mode="interp")
    assert np.abs(ours - scipy).max() < 1e-10 * np.abs(scipy).max()


def test_figaroh_bounded_lmi_keeps_friction_and_armature_physical():
    """`identify_figaroh.bounded_lmi` solves FIGAROH's direct LMI objective with viscous,
    Coulomb and armature ≥ 0: a physical least-squares solution comes back (in robodyn's
    layout), and one with a negative armature comes back with it at 0 and the body's
    pseudo-inertia positive semidefinite."""
    module = benchmark("identify_figaroh")
    rng = np.random.default_rng(3)
    body = np.array([2.0, 0.02, -0.01, 0.1, 0.03, 0.0, 0.03, 0.0, 0.0, 0.02])
    names = [f"{k}_j" for k in module.KEYS] + [f"{e}_j" for e in module.EXTRAS]
    R = np.triu(rng.normal(size=(14, 14))) + 5 * np.eye(14)
    for armature, expected in ((0.05, 0.05), (-0.05, 0.0)):
        theta = np.concatenate([body, [0.3, 0.5, armature, 0.1]])  # fv, fs, ia, off
        saved = {"R": R, "Qt_tau": R @ theta, "coord_scale": np.ones(14),
                 "prior": np.concatenate([body * 1.1, np.zeros(4)]), "names": np.array(names)}
        x = module.bounded_lmi(saved, 1)
        assert x.shape == (14,)
        assert x[12] == pytest.approx(expected, abs=1e-5)  # robodyn's layout: b, c, armature
        assert np.all(x[10:13] >= 0)
        if armature > 0:
            assert np.allclose(x, np.concatenate([body, [0.3, 0.5, armature, 0.1]]),
                               atol=1e-5)
        pseudo = benchmark("identify").pseudo_inertia(x[:10])
        assert np.linalg.eigvalsh(pseudo)[0] > -1e-8
