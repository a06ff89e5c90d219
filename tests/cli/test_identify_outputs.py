"""identify's outputs: the summary's format from its suffix, -o a URDF, --rotors-output a
TOML, no two outputs one file and no run given twice: usage errors before any work."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli
from support_identify import IR6, noisy_run, perturbed, truth_of


def run(*arguments: str):
    """The CLI's result for `identify` with the arguments."""
    return CliRunner().invoke(cli, ["identify", *arguments])


@pytest.fixture
def recorded(tmp_path):
    """A short run of a perturbed ir6 with measured torques, in tmp_path."""
    rng = np.random.default_rng(3)
    truth = truth_of(perturbed(IR6.read_text(), rng), rng)
    return noisy_run(tmp_path / "run.csv", truth, rng, seconds=10, rate=100)


def refused(done, *words: str) -> None:
    """A usage error (exit 2) whose message holds the words."""
    assert done.exit_code == 2, done.output
    assert all(word in done.output for word in words), done.output


def test_summary_and_urdf_one_file_is_refused_and_the_urdf_kept(tmp_path):
    """-o out.urdf --summary out.urdf (also by ./, a symlink, a hard link, --format json):
    exit 2 and out.urdf is untouched."""
    run_file = tmp_path / "run.csv"
    run_file.write_text("t,q_j1,tau_j1\n0,0,0\n")
    out = tmp_path / "out.urdf"
    out.write_text("<robot name='kept'/>")
    os.symlink(out, tmp_path / "link.urdf")
    os.link(out, tmp_path / "hard.urdf")
    for summary in (out, tmp_path / "." / "out.urdf", tmp_path / "link.urdf",
                    tmp_path / "hard.urdf"):
        done = run("ir6", "--trajectory", str(run_file), "-o", str(out), "--format", "json",
                   "--summary", str(summary))
        refused(done, "--output", "--summary", "the same file")
        assert out.read_text() == "<robot name='kept'/>"


def test_rotor_file_and_urdf_one_file_is_refused(tmp_path):
    """--rotors-output and --summary naming one file: exit 2."""
    run_file = tmp_path / "run.csv"
    run_file.write_text("t,q_j1,tau_j1\n0,0,0\n")
    done = run("ir6", "--trajectory", str(run_file), "--rotors-output",
               str(tmp_path / "r.toml"), "--summary", str(tmp_path / "r.toml"))
    refused(done, "--rotors-output", "--summary", "the same file")


@pytest.mark.parametrize(("option", "name", "words"), [
    ("-o", "p3.txt", (".urdf",)), ("-o", "p3.toml", (".urdf",)),
    ("--rotors-output", "p3.yaml", (".toml",)), ("--rotors-output", "p3.urdf", (".toml",)),
    ("--summary", "s.xlsx", ("'.xlsx'", "json (.json)", "md (.md")),
])
def test_an_output_suffix_robodyn_cannot_write_is_a_usage_error(tmp_path, option, name,
                                                                words):
    """-o other than .urdf/.xml, --rotors-output other than .toml, --summary .xlsx: exit 2
    naming what is expected, nothing written."""
    run_file = tmp_path / "run.csv"
    run_file.write_text("t,q_j1,tau_j1\n0,0,0\n")
    done = run("ir6", "--trajectory", str(run_file), option, str(tmp_path / name))
    refused(done, name, *words)
    assert not (tmp_path / name).exists()


def test_a_run_both_fitted_and_held_out_or_given_twice_is_refused(tmp_path):
    """--validate X with X a --trajectory, or one run twice (by another path): exit 2."""
    run_file = tmp_path / "run.csv"
    run_file.write_text("t,q_j1,tau_j1\n0,0,0\n")
    refused(run("ir6", "--trajectory", str(run_file), "--validate", str(run_file)),
            "--validate", "same run")
    refused(run("ir6", "--trajectory", str(run_file), "--trajectory",
                str(tmp_path / "." / "run.csv")), "same run")


def test_summary_suffix_sets_its_format(tmp_path, recorded):
    """--summary s.json is JSON and s.md Markdown (no --format); --format md with s.json
    is a usage error."""
    done = run("ir6", "--trajectory", str(recorded), "--summary", str(tmp_path / "s.json"),
               "-o", str(tmp_path / "new.urdf"))
    assert done.exit_code == 0, done.output
    assert json.loads((tmp_path / "s.json").read_text())["command"] == "identify"
    assert (tmp_path / "new.urdf").read_text().lstrip().startswith("<")
    done = run("ir6", "--trajectory", str(recorded), "--summary", str(tmp_path / "s.md"))
    assert done.exit_code == 0, done.output
    assert (tmp_path / "s.md").read_text().startswith("# identify")
    refused(run("ir6", "--trajectory", str(recorded), "--format", "md", "--summary",
                str(tmp_path / "t.json")), "--format md")
