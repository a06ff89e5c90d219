"""`check --jobs N`: files checked in worker processes give the serial results, in order."""

from __future__ import annotations

import json
import os
from dataclasses import replace

import pytest
from click.testing import CliRunner

from robodyn.checks import runner
from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_paths
from robodyn.cli import cli
from robodyn.description.samples import samples_dir
from robodyn.errors import URDFError

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="workers are forked")


@pytest.fixture
def files(tmp_path):
    """The bundled robots, a broken file and one with a bad inertia, unsorted by size."""
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='r'>\n<link name='a'>\n</robot>")
    bad = tmp_path / "bad.urdf"
    bad.write_text((samples_dir() / "pendulum.urdf").read_text().replace(
        'ixx="', 'ixx="-', 1))
    bundled = sorted(str(p) for p in samples_dir().glob("*.urdf"))
    return [bundled[0], str(broken), *bundled[1:], str(bad)]


def test_workers_give_the_serial_report(files):
    """Findings, their order and every measured number are those of a serial check."""
    serial = check_paths(files, CheckOptions(jobs=1, collect=True))
    counted: list[int] = []
    parallel = check_paths(files, CheckOptions(jobs=2, collect=True), counted.append)
    assert parallel.files == serial.files == files
    assert parallel.findings == serial.findings
    assert {f.rule for f in serial.findings} >= {"S002", "I002"}
    assert sum(counted) == len(files)
    for ours, theirs in zip(parallel.results, serial.results, strict=True):
        assert ours.path == theirs.path
        assert ours.evidence.keys() == theirs.evidence.keys()
        assert repr(ours.evidence) == repr(theirs.evidence)  # floats printed in full


def test_a_worker_that_dies_leaves_its_file_to_the_parent(files, monkeypatch):
    """A worker killed mid-file (a crash in a native library) is no hang and no lost
    file: the parent checks what the workers did not finish."""
    parent = os.getpid()
    checked = runner.check_file_result

    def dying(path, options):
        if os.getpid() != parent and path.endswith("scara.urdf"):
            os._exit(9)
        return checked(path, options)

    monkeypatch.setattr(runner, "check_file_result", dying)
    options = CheckOptions(jobs=2)
    report = check_paths(files, options)
    assert report.files == files
    assert report.findings == check_paths(files, replace(options, jobs=1)).findings


def test_errors_cross_from_workers_whole():
    """Problems found in a worker reach the parent with every attribute (pickled)."""
    import pickle

    error = URDFError("r.urdf", 3, "no name", "name it", rule="S004", subject="a",
                      calls=(("m.xacro", 2, "leg"),))
    again = pickle.loads(pickle.dumps(error))
    assert type(again) is URDFError
    assert (str(again), again.line, again.rule, again.subject, again.calls, again.hint) == (
        str(error), 3, "S004", "a", (("m.xacro", 2, "leg"),), "name it")


def test_cli_jobs_output_is_byte_identical(files):
    runs = [CliRunner().invoke(cli, ["check", "--format", "json", "--fail-on", "never",
                                      "--jobs", jobs, *files]) for jobs in ("1", "2")]
    assert [r.exit_code for r in runs] == [0, 0]
    assert runs[0].output == runs[1].output
    report = json.loads(runs[0].output)
    assert report["summary"]["files"] == len(files)
    assert {f["rule"] for f in report["findings"]} >= {"S002", "I002"}
