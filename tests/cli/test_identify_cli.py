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


def test_a_bag_of_two_joint_state_topics_is_read_by_topic(tmp_path):
    """A bag with a second JointState topic (ir6's run, and a copy at half the values):
    without --topic the error's hint names --topic, which identify takes; with it the
    chosen topic is fitted; --time-source receive reads a bag whose stamps jump back."""
    from pathlib import Path

    from robodyn.runs.bags import read_bag

    from bag_support import Message, write_messages

    data = Path(__file__).parents[1] / "data" / "ir6_run.mcap"
    names = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]
    states = read_bag(str(data), names)
    stamps = states.origin_ns + np.round(states.t * 1e9).astype(np.int64)
    messages = []
    for k, stamp in enumerate(stamps.tolist()):
        jumped = stamp - (5_000_000_000 if k >= 300 else 0)  # a clock reset halfway
        messages += [Message(stamp + 1000, jumped, names, states.position[k],
                             states.velocity[k], states.effort[k]),  # type: ignore[index]
                     Message(stamp + 2000, jumped, names, 0.5 * states.position[k],
                             topic="/other/joint_states")]
    bag = write_messages(tmp_path / "two.mcap", "mcap-file", messages)
    runner = CliRunner()
    done = runner.invoke(cli, ["identify", "ir6", "--trajectory", str(bag)])
    assert done.exit_code == 3 and "2 JointState topics" in done.output, done.output
    assert "--topic" in done.output
    done = runner.invoke(cli, ["identify", "ir6", "--trajectory", str(bag), "--topic",
                               "/joint_states"])
    assert done.exit_code == 3 and "jump back by 4.990 s" in done.output, done.output
    assert "--time-source receive" in done.output
    done = runner.invoke(cli, ["identify", "ir6", "--trajectory", str(bag), "--topic",
                               "/joint_states", "--time-source", "receive", "--format",
                               "json"])
    assert done.exit_code == 0, done.output
    assert json.loads(done.output)["holdout"]["per_joint"][0]["rms_after"] < 0.1
