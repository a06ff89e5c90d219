"""The recorded-run section on a pendulum swing whose measured torque is the closed form
τ = (I_yy + m l²) q̈ + m g l sin q + b q̇ + c sign q̇ (so the model explains it), and on
a run without measured torques (no section)."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.calc.loading import load
from robodyn.checks.options import CheckOptions
from robodyn.description.load import load_description
from robodyn.findings import FileResult
from robodyn.reports import measured
from robodyn.reports.blocks import Paragraph, Plot, Table
from robodyn.reports.measured import measured_section
from robodyn.reports.record import RobotReport

T = np.linspace(0.0, 2.0, 401)
Q = 0.5 * np.sin(2 * T)
QD, QDD = np.cos(2 * T), -2.0 * np.sin(2 * T)
TAU = 0.251 * QDD + 9.81 * 0.5 * np.sin(Q) + 0.05 * QD + 0.1 * np.sign(QD)


def _report(folder, measured: bool) -> RobotReport:  # type: ignore[no-untyped-def]
    path = folder / ("measured.csv" if measured else "plain.csv")
    columns = [T, Q, QD, QDD] + ([TAU] if measured else [])
    path.write_text("t,q_pivot,qd_pivot,qdd_pivot" + (",tau_pivot" if measured else "")
                    + "\n" + "\n".join(",".join(f"{v:.17g}" for v in row)
                                       for row in zip(*columns, strict=True)))
    report = RobotReport(FileResult("pendulum", [], {}, load_description("pendulum")),
                         CheckOptions())
    report.trajectory = load("pendulum").inverse_trajectory(str(path), series=1000)
    return report


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> RobotReport:
    """The pendulum's report with the swing and its exact measured torque."""
    return _report(tmp_path_factory.mktemp("recorded"), True)


def test_a_run_without_measured_torque_has_no_section(tmp_path):
    """No tau_ columns (no comparison groups), or no run at all: None."""
    assert measured_section(_report(tmp_path, False), True) is None
    assert measured_section(RobotReport(FileResult("x", []), CheckOptions()), True) is None


def test_tables_compare_the_measured_torque_with_the_model(recorded):
    """The text names the measured joints; a table per comparison group, captioned by
    its title: the RMS of τ_meas is the closed form's, the residual ~0 and explained 1."""
    blocks = measured_section(recorded, False).blocks
    assert isinstance(blocks[0], Paragraph) and "(pivot)" in blocks[0].text
    tables = [b for b in blocks if isinstance(b, Table)]
    assert [t.caption for t in tables] == [g.title for g in recorded.trajectory.groups]
    comparison = dict(zip(tables[0].header, tables[0].rows[0], strict=True))
    assert float(comparison["RMS τ_meas [N·m]"]) == pytest.approx(
        np.sqrt(np.mean(TAU**2)), rel=1e-4)
    assert abs(float(comparison["RMS residual [N·m]"])) < 1e-6
    assert float(comparison["explained"]) == pytest.approx(1.0, abs=1e-6)
    assert all(t.align == "l" + "r" * (len(t.header) - 1) for t in tables)


def test_the_plot_is_there_only_with_plots(recorded, monkeypatch):
    """With plots, one τ_meas(t) against τ(t) plot of the run's series (the joint
    revolute) saying how the run is drawn."""
    drawn = []
    monkeypatch.setattr(measured, "measured_plot", lambda series, prismatic: drawn.append(
        (series is recorded.trajectory.series, prismatic)) or "<svg/>")
    plots = [b for b in measured_section(recorded, True).blocks if isinstance(b, Plot)]
    assert [p.key for p in plots] == ["trajectory-measured"]
    assert "every sample is drawn" in plots[0].caption and drawn == [(True, [False])]
    assert not any(isinstance(b, Plot) for b in measured_section(recorded, False).blocks)
