"""`robodyn.report`: its settings for people, the stages it reports, the file it writes,
the command it records, and the targets of a run file; on the bundled two-link arm and
pendulum with a short check."""

from __future__ import annotations

from datetime import datetime
from types import SimpleNamespace

import pinocchio as pin
import pytest

import robodyn
from robodyn.calc.loading import load
from robodyn.checks.options import CheckOptions
from robodyn.errors import InputError
from robodyn.findings import FileResult
from robodyn.model import Payload
from robodyn.reports import robot_report as R

QUICK = {"samples": 4, "duration": 0.05}


def test_versions_are_robodyns_and_pinocchios():
    """The two versions a report records, as the packages give them."""
    assert R.versions() == {"robodyn": robodyn.__version__, "pinocchio": pin.__version__}


def test_settings_name_every_option_that_is_set():
    """The URDF, robot and hash, gravity, payload, samples, drift run and condition
    limit always; base, contacts, locks, rules and xacro arguments only when set."""
    description = SimpleNamespace(name="arm", sha256="abc")
    result = FileResult("arm.urdf", [], {"payload": {"frame": "tool0"}}, description)
    plain = dict(R.describe_settings(result, CheckOptions()))
    assert list(plain) == ["URDF", "robot", "SHA-256", "gravity", "payload", "sampled poses",
                           "energy-drift run", "condition limit", "configuration"]
    assert plain["gravity"] == "0 0 -9.81 m/s²" and plain["payload"] == "none"
    assert plain["configuration"] == "none"
    options = CheckOptions(payload=Payload(2.0, None, (0.0, 0.0, 0.1)), base="floating",
                           contacts=("lf", "rf"), lock=("knee",),
                           select=frozenset({"D002", "D001"}), ignore=frozenset({"I003"}),
                           samples=8, seed=3)
    rows = dict(R.describe_settings(result, options, "robodyn.toml"))
    assert rows["payload"] == "2 kg at tool0, CoM 0 0 0.1 m"
    assert rows["sampled poses"].startswith("8 (seed 3,")
    assert rows["base"].startswith("floating") and rows["contacts"].startswith("lf, rf")
    assert rows["locked in the simulation"] == "knee"
    assert rows["rules selected"] == "D001, D002" and rows["rules ignored"] == "I003"
    assert rows["configuration"] == "robodyn.toml"


@pytest.fixture
def sketched(monkeypatch):  # type: ignore[no-untyped-def]
    """The report's plots as placeholders (their drawing is tested in render/)."""
    from robodyn.reports import diagnostics, holding

    for module, name in ((diagnostics, "spectrum_plot"), (diagnostics, "energy_plot"),
                         (holding, "holding_plot"), (holding, "capacity_plot")):
        monkeypatch.setattr(module, name, lambda *args: "<svg/>")


def test_report_writes_the_file_and_reports_its_stages(tmp_path, sketched):
    """A report to a file: the check then the page, each stage counted; the command
    recorded is the Python call; the page is there."""
    stages = []
    out = tmp_path / "arm.html"
    made = R.report("two_link_arm", str(out), on_progress=lambda d, n: stages.append((d, n)),
                    **QUICK)
    assert stages == [(1, 2), (2, 2)]
    assert made.command == f"robodyn.report('two_link_arm', {str(out)!r})"
    assert "<title>robodyn report: two_link_arm</title>" in out.read_text()
    assert made.options.collect and made.options.samples == 4
    assert "made" not in dict(made.settings)  # no timestamp by default


def test_report_with_a_payload_and_a_timestamp():
    """A payload given as text is placed at the arm's one end effector, its armature is
    recorded (none), and `timestamp` appends when it was made, in UTC."""
    made = R.report("two_link_arm", payload="2 kg", gravity="0 0 -9.81", timestamp=True,
                    command="robodyn report two_link_arm", **QUICK)
    assert made.options.payload is not None and made.options.payload.mass == 2.0
    settings = dict(made.settings)
    assert settings["payload"] == "2 kg at link2, CoM 0 0 0 m"
    assert made.command == "robodyn report two_link_arm" and made.armature == {}
    when = datetime.fromisoformat(settings["made"])
    assert when.utcoffset() is not None and when.utcoffset().total_seconds() == 0
    assert made.trajectory is None and made.targets is None


def test_a_mistyped_robot_is_an_error_not_a_report(tmp_path):
    """A URDF path that does not exist raises, naming it, rather than reporting it."""
    with pytest.raises(InputError, match=r"nowhere\.urdf"):
        R.report(str(tmp_path / "nowhere.urdf"), **QUICK)


def test_a_run_without_targets_has_none(tmp_path):
    """A plain t, q_ run (no qref_ columns) and a stream of joint states: no targets."""
    path = tmp_path / "run.csv"
    path.write_text("t,q_pivot\n0,0\n0.1,0.1\n0.2,0.2\n")
    robot = load("pendulum").model
    assert R.run_targets(str(path), robot) is None
    assert R.run_targets(str(tmp_path / "states.yaml"), robot) is None


def test_from_check_records_the_check():
    """A check's file becomes a report with its fail-on, command and settings."""
    result = FileResult("a.urdf", [])
    made = R.from_check(result, CheckOptions(), "warning", "robodyn check a.urdf", "c.toml")
    assert made.result is result and made.fail_on == "warning"
    assert made.command == "robodyn check a.urdf"
    assert dict(made.settings)["configuration"] == "c.toml"
    assert made.versions == R.versions()
