"""The trajectory section on a pendulum swing (its peak torque against the closed form
τ = (I_yy + m l²) q̈ + m g l sin q + b q̇ + c sign q̇), and how a plot says it drew
its run (every sample, or min–max buckets)."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.calc.loading import load
from robodyn.checks.options import CheckOptions
from robodyn.description.load import load_description
from robodyn.dynamics.series import Bands
from robodyn.findings import FileResult
from robodyn.reports import trajectory
from robodyn.reports.blocks import Paragraph, Plot, Table
from robodyn.reports.record import RobotReport
from robodyn.reports.trajectory import how_drawn, trajectory_section

T = np.linspace(0.0, 2.0, 401)
Q = 0.5 * np.sin(2 * T)


def _closed_form() -> np.ndarray:
    """The pendulum's τ: 1 kg at 0.5 m, I_yy 0.001, damping 0.05, friction 0.1."""
    qd, qdd = np.cos(2 * T), -2.0 * np.sin(2 * T)
    return (0.001 + 0.25) * qdd + 9.81 * 0.5 * np.sin(Q) + 0.05 * qd + 0.1 * np.sign(qd)


@pytest.fixture(scope="module")
def swing(tmp_path_factory) -> RobotReport:
    """The pendulum's report with a 2 s swing q = 0.5 sin 2t run through it."""
    path = tmp_path_factory.mktemp("swing") / "swing.csv"
    path.write_text("t,q_pivot\n" + "\n".join(f"{t:.17g},{q:.17g}" for t, q in zip(T, Q,
                                                                              strict=True)))
    result = FileResult("pendulum", [], {}, load_description("pendulum"))
    report = RobotReport(result, CheckOptions())
    report.trajectory = load("pendulum").inverse_trajectory(str(path), series=1000)
    return report


def test_no_trajectory_no_section():
    """A report without a run has no trajectory section."""
    assert trajectory_section(RobotReport(FileResult("x", []), CheckOptions()), True) is None


def test_the_table_has_the_peak_torque_and_the_limits(swing):
    """One row per joint: its peak |τ| within 0.1 % of the closed form's, the URDF's
    10 N·m effort and 6 rad/s velocity limits; the caption is the run's facts."""
    table = trajectory_section(swing, False).blocks[0]
    assert isinstance(table, Table)
    header, (row,) = table.header, table.rows
    assert header[0] == "joint" and table.align == "l" + "r" * (len(header) - 1)
    cell = dict(zip(header, row, strict=True))
    assert float(cell["peak |τ| [N·m]"]) == pytest.approx(np.abs(_closed_form()).max(),
                                                          rel=1e-3)
    assert cell["limit [N·m]"] == "10" and cell["q̇ limit [rad/s]"] == "6"
    assert "samples: 401" in table.caption.split("; ")


def test_plots_are_torque_speed_and_power(swing, monkeypatch):
    """With plots: τ(t), q̇(t) and power, drawn against the effort limit, the velocity
    limit and their product (10 N·m × 6 rad/s), the joint revolute; each says every
    sample is drawn (401 rows fit in the 1000 buckets); without plots, none."""
    drawn = []

    def plot(series, quantity, limits, prismatic):  # type: ignore[no-untyped-def]
        drawn.append((quantity, limits.tolist(), prismatic))
        return "<svg/>"

    monkeypatch.setattr(trajectory, "trajectory_plot", plot)
    plots = [b for b in trajectory_section(swing, True).blocks if isinstance(b, Plot)]
    assert [p.key for p in plots] == ["trajectory-tau", "trajectory-qd", "trajectory-power"]
    assert drawn == [("tau", [10.0], [False]), ("qd", [6.0], [False]),
                     ("power", [60.0], [False])]
    assert all(p.caption.endswith("; every sample is drawn.") for p in plots)
    assert not any(isinstance(b, Plot) for b in trajectory_section(swing, False).blocks)


def test_notes_and_warnings_follow_the_table(swing):
    """Each of the run's notes is a note paragraph after the table, in order."""
    blocks = trajectory_section(swing, False).blocks
    notes = [b.text for b in blocks if isinstance(b, Paragraph) and b.kind == "note"]
    assert notes == swing.trajectory.notes and notes


def test_how_drawn_says_whether_buckets_were_merged():
    """Fewer rows than buckets: every sample; more: the row count and the buckets."""
    few = Bands(["j"], 10, ("q",))
    few.fold(np.arange(5.0), [np.zeros((5, 1))])
    assert how_drawn(few) == "every sample is drawn"
    many = Bands(["j"], 10, ("q",))
    many.fold(np.arange(100.0), [np.zeros((100, 1))])
    assert not many.exact
    assert how_drawn(many) == (f"100 samples are drawn as the min–max band of "
                               f"{len(many.time)} buckets, so peaks survive")
    assert 10 <= len(many.time) <= 20
