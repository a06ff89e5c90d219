"""robodyn identify through the CLI: inverse on NEW.urdf + NEW.toml reproduces the
summary's validation numbers; bad input exits 3 with one line and nothing written."""

from __future__ import annotations

import json

import numpy as np
from click.testing import CliRunner

from robodyn.cli import cli
from support_identify import IR6, noisy_run, perturbed, truth_of


def test_inverse_reproduces_the_validation_numbers(tmp_path):
    """`inverse NEW.urdf --rotors NEW.toml --trajectory RUN3` gives the held-out residual
    RMS and peak identify's JSON summary reports, joint by joint."""
    rng = np.random.default_rng(8)
    truth = truth_of(perturbed(IR6.read_text(), rng), rng)
    fit = noisy_run(tmp_path / "fit.csv", truth, rng, seconds=25, rate=100)
    check = noisy_run(tmp_path / "check.csv", truth, rng, seconds=8, rate=100)
    runner = CliRunner()
    done = runner.invoke(cli, ["identify", "ir6", "--trajectory", str(fit), "--validate",
                               str(check), "-o", str(tmp_path / "new.urdf"),
                               "--rotors-output", str(tmp_path / "new.toml"),
                               "--format", "json"])
    assert done.exit_code == 0, done.output
    summary = json.loads(done.output)["holdout"]["per_joint"]
    again = runner.invoke(cli, ["inverse", str(tmp_path / "new.urdf"), "--rotors",
                                str(tmp_path / "new.toml"), "--trajectory", str(check),
                                "-o", str(tmp_path / "tau.csv"), "--format", "json"])
    assert again.exit_code == 0, again.output
    inverse = json.loads(again.output)
    assert np.allclose(inverse["residual_rms"], [j["rms_after"] for j in summary], rtol=1e-5)
    assert np.allclose(inverse["residual_peak"], [j["peak_after"] for j in summary],
                       rtol=1e-5)
    assert (tmp_path / "new.toml").read_text().count("offset =") == 6


def test_nan_torque_exits_3_and_writes_nothing(tmp_path):
    """A run with a NaN torque: exit 3, one `Error:` line, no output file."""
    run = tmp_path / "run.csv"
    t = np.arange(0, 2, 0.01)
    lines = ["t,q_pivot,tau_pivot"] + [f"{x:g},{np.sin(x):g},{np.cos(x):g}" for x in t]
    lines[5] = lines[5].rsplit(",", 1)[0] + ",nan"
    run.write_text("\n".join(lines) + "\n")
    done = CliRunner().invoke(cli, ["identify", "pendulum", "--trajectory", str(run), "-o",
                                    str(tmp_path / "new.urdf")])
    assert done.exit_code == 3
    assert done.output.startswith("Error: ") and done.output.count("\n") == 1
    assert not (tmp_path / "new.urdf").exists()


def test_help_ends_with_a_runnable_example():
    """identify --help shows its example."""
    done = CliRunner().invoke(cli, ["identify", "--help"])
    assert done.exit_code == 0 and "robodyn identify ir6 --trajectory" in done.output
