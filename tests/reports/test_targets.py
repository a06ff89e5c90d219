"""The simulate-run section: q(t) against qref(t) of a run file with qref_ columns, read
by `robot_report.run_targets`, and no section without them."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.calc.loading import load
from robodyn.checks.options import CheckOptions
from robodyn.description.load import load_description
from robodyn.findings import FileResult
from robodyn.reports.blocks import Paragraph, Plot
from robodyn.reports.record import RobotReport
from robodyn.reports.robot_report import run_targets
from robodyn.reports.targets import targets_section

T = np.linspace(0.0, 1.0, 101)


@pytest.fixture(scope="module")
def simulated(tmp_path_factory) -> RobotReport:
    """The pendulum's report with q(t) and a target qref(t) 0.1 rad above it."""
    path = tmp_path_factory.mktemp("targets") / "run.csv"
    q = 0.3 * np.sin(T)
    path.write_text("t,q_pivot,qref_pivot\n" + "\n".join(
        f"{t:.17g},{a:.17g},{a + 0.1:.17g}" for t, a in zip(T, q, strict=True)))
    report = RobotReport(FileResult("pendulum", [], {}, load_description("pendulum")),
                         CheckOptions())
    report.targets = run_targets(str(path), load("pendulum").model)
    return report


def test_without_targets_there_is_no_section():
    """A report whose run has no qref_ columns (targets None) has no such section."""
    assert targets_section(RobotReport(FileResult("x", []), CheckOptions()), True) is None


def test_the_targets_read_are_the_files(simulated):
    """The bands hold the file's q and its qref (every row kept: 101 fit the buckets)."""
    bands = simulated.targets
    low, high = bands.band("qref")
    np.testing.assert_allclose(low[:, 0], 0.3 * np.sin(T) + 0.1, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(low, high)


def test_plot_only_with_plots(simulated):
    """Without plots, the explaining paragraph only; with them, the q(t)-against-target
    plot, every sample drawn."""
    (text,) = targets_section(simulated, False).blocks
    assert isinstance(text, Paragraph) and "qref_<joint>" in text.text
    blocks = targets_section(simulated, True).blocks
    assert isinstance(blocks[1], Plot) and blocks[1].key == "trajectory-targets"
    assert blocks[1].caption.endswith("; every sample is drawn.")
    assert "revolute joints in degrees" in blocks[1].caption
