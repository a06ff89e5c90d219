"""Plots of a run in a report: τ_meas against τ_model of a recorded run, q(t) against the
target of a simulate run; their data are the file's, names stay text, bytes repeat."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np
import pyarrow.csv as pacsv
import pytest
from click.testing import CliRunner

from robodyn.cli import cli
from robodyn.render.plots import BLUE, ORANGE

import support_plots
from support import DATA, EVIL_JOINT

SIMULATE = ["simulate", "two_link_arm", "--q0", "0 0", "--controller", "pd-gravity",
            "--target", "45 deg, -30 deg", "--kp", "200", "--duration", "1"]
JOINTS = ["shoulder", "elbow"]
TARGET = np.radians([45.0, -30.0])  # [rad]
RUN_PLOTS = {"trajectory-measured", "trajectory-targets"}


def invoke(*args: str) -> None:
    """Run a robodyn command; it must succeed."""
    result = CliRunner().invoke(cli, list(args), catch_exceptions=False)
    assert result.exit_code == 0, result.output


def columns(path: Path) -> dict[str, np.ndarray]:
    """A CSV file's columns, read by pyarrow (independently of robodyn's readers)."""
    table = pacsv.read_csv(path)
    return {name: table[name].to_numpy() for name in table.column_names}


@pytest.fixture(scope="session")
def simulated(tmp_path_factory):  # type: ignore[no-untyped-def]
    """A pd-gravity run of two_link_arm to 45°, −30°, what `inverse` makes of it, its
    RobotReport (what the renderers read) and that report's pages as HTML and Markdown
    (made once: `report` writes its pages from the one report it makes)."""
    from robodyn.reports.pages import write_report
    from robodyn.reports.robot_report import report

    folder = tmp_path_factory.mktemp("simulated")
    run, tau = folder / "RUN.csv", folder / "tau.csv"
    invoke(*SIMULATE, "-o", str(run))
    invoke("inverse", "two_link_arm", "--trajectory", str(run), "-o", str(tau))
    made = report("two_link_arm", trajectory=str(run))
    with support_plots.shared():  # the Markdown page's plots are the HTML page's
        for page in ("r.html", "r.md"):
            write_report(made, str(folder / page), [str(run)])
    return run, tau, folder / "r.html", folder / "r.md", made


def drawn(monkeypatch, plot, *args):  # type: ignore[no-untyped-def]
    """What a joint plot draws: per panel title, its lines as (colour, x, y)."""
    import robodyn.render.joint_plots as joint_plots

    panels = {}

    def capture(fig):  # type: ignore[no-untyped-def]
        for ax in fig.axes:
            panels[ax.get_title(loc="left")] = [
                (line.get_color(), np.asarray(line.get_xdata(), dtype=float),
                 np.asarray(line.get_ydata(), dtype=float)) for line in ax.lines]
        return "<svg/>"

    monkeypatch.setattr(joint_plots, "svg_text", capture)
    plot(*args)
    return panels


def bands(lines, color):  # type: ignore[no-untyped-def]
    """The (x, high, low) of the band drawn in `color` (its edges: high, then low)."""
    edges = [line for line in lines if line[0] == color]
    assert len(edges) == 2, [line[0] for line in lines]
    return edges[0][1], edges[0][2], edges[1][2]


@pytest.fixture(scope="session")
def made(simulated):  # type: ignore[no-untyped-def]
    """The RobotReport of the simulate run (what the renderers read)."""
    return simulated[4]


def test_measured_torque_is_the_files_and_the_model_is_inverses(simulated, made,
                                                                monkeypatch):
    """τ_meas drawn is the run's tau_ columns; τ_model drawn is what `inverse` writes for
    the run, which for a simulate run is the same τ to rounding."""
    from robodyn.render.joint_plots import measured_plot

    run, tau = columns(simulated[0]), columns(simulated[1])
    series = made.trajectory.series
    assert series.exact and series.rows == len(run["t"]) == 1001
    panels = drawn(monkeypatch, measured_plot, series, [False, False])
    assert set(panels) == set(JOINTS)
    worst = 0.0
    for name, lines in panels.items():
        x, high, low = bands(lines, ORANGE)
        assert np.array_equal(x, run["t"])
        assert np.array_equal(high, run[f"tau_{name}"]) and np.array_equal(low, high)
        x, model, low = bands(lines, BLUE)
        assert np.allclose(model, tau[f"tau_{name}"], rtol=0, atol=1e-12)
        assert np.array_equal(low, model)
        worst = max(worst, float(np.abs(model - high).max()))
    assert worst < 1e-9


def test_q_and_its_target_are_the_files_and_end_at_the_target(simulated, made,
                                                              monkeypatch):
    """q(t) and qref(t) drawn are the run's q_ and qref_ columns in degrees; the last
    target point is the --target, and q settles near it."""
    from robodyn.render.joint_plots import targets_plot

    run = columns(simulated[0])
    targets = made.targets
    assert targets.exact and targets.names == JOINTS
    assert np.allclose(targets.band("qref")[1][-1], TARGET, rtol=0, atol=1e-15)
    panels = drawn(monkeypatch, targets_plot, targets, [False, False])
    for j, name in enumerate(JOINTS):
        x, q, low = bands(panels[name], BLUE)
        assert np.array_equal(x, run["t"]) and np.array_equal(q, low)
        assert np.allclose(q, np.degrees(run[f"q_{name}"]), rtol=1e-15, atol=0)
        _, qref, _ = bands(panels[name], ORANGE)
        assert np.allclose(qref, np.degrees(run[f"qref_{name}"]), rtol=1e-15, atol=0)
        assert abs(np.radians(qref[-1]) - TARGET[j]) < 1e-12
        assert abs(np.radians(q[-1]) - TARGET[j]) < 0.01  # pd-gravity settles within 2 %


def test_a_bags_joint_state_effort_is_drawn_against_the_model(tmp_path, monkeypatch):
    """A ROS bag with JointState effort: the report's τ_meas and τ_model are the
    tau_measured_ and tau_ columns `inverse` writes for the bag; the page has the plot."""
    from robodyn.render.joint_plots import measured_plot
    from robodyn.reports.robot_report import report

    bag = str(DATA / "ir6_run.mcap")
    invoke("inverse", "ir6", "--trajectory", bag, "-o", str(tmp_path / "tau.csv"))
    tau = columns(tmp_path / "tau.csv")
    made = report("ir6", str(tmp_path / "bag.md"), trajectory=bag)
    assert (tmp_path / "bag-plots" / "trajectory-measured.svg").is_file()
    series = made.trajectory.series
    assert series.exact
    panels = drawn(monkeypatch, measured_plot, series, [False] * len(series.names))
    for name in series.names:
        x, measured, _ = bands(panels[name], ORANGE)
        assert np.allclose(x, tau["t"], rtol=0, atol=1e-12)
        assert np.allclose(measured, tau[f"tau_measured_{name}"], rtol=1e-15, atol=1e-12)
        _, model, _ = bands(panels[name], BLUE)
        assert np.allclose(model, tau[f"tau_{name}"], rtol=1e-15, atol=1e-12)


def test_both_reports_have_the_plots_and_the_comparison_table(simulated):
    """The HTML page and the Markdown page hold the two plots (valid SVG) and, beside the
    τ plot, the residual table whose RMS τ_meas is the file's."""
    run = columns(simulated[0])
    html, markdown = simulated[2].read_text(), simulated[3].read_text()
    for key in RUN_PLOTS:
        assert f'id="plot-{key}"' in html
        ET.parse(simulated[3].parent / "r-plots" / f"{key}.svg")
        assert f"](r-plots/{key}.svg)" in markdown
    section = markdown[markdown.index("## Recorded run"):markdown.index("## Simulate run")]
    assert section.index("RMS residual") < section.index("trajectory-measured.svg")
    for name in JOINTS:
        row = next(line for line in section.splitlines() if line.startswith(f"| {name} |"))
        rms = float(row.split("|")[2])
        assert rms == pytest.approx(np.sqrt(np.mean(run[f"tau_{name}"] ** 2)), rel=1e-5)
        assert abs(float(row.split("|")[4])) < 1e-9  # peak |τ_meas − τ_model|


def test_long_runs_are_decimated_keeping_the_extremes(simulated):
    """q and qref of a run longer than the points asked for: bounded buckets, each band
    holding the extremes of the file's columns."""
    from robodyn.api import load
    from robodyn.reports.robot_report import run_targets

    run = columns(simulated[0])
    targets = run_targets(str(simulated[0]), load("two_link_arm").model, points=40)
    assert not targets.exact and len(targets.time) <= 81 and targets.rows == 1001
    low, high = targets.band("q")
    for j, name in enumerate(JOINTS):
        assert low[:, j].min() == run[f"q_{name}"].min()
        assert high[:, j].max() == run[f"q_{name}"].max()
    assert targets.time[0] >= 0 and targets.time[-1] <= 1.0


def test_parquet_and_header_units_give_the_same_targets(simulated, tmp_path):
    """A Parquet run, and a CSV whose qref_ columns are in degrees, give the targets the
    SI CSV gives."""
    import pyarrow.parquet as pq

    from robodyn.api import load
    from robodyn.reports.robot_report import run_targets

    model = load("two_link_arm").model
    table = pacsv.read_csv(simulated[0])
    pq.write_table(table, tmp_path / "run.parquet")
    degrees = table.select(["t", *(f"q_{n}" for n in JOINTS), *(f"qref_{n}" for n in JOINTS)])
    text = "t," + ",".join(f"q_{n}" for n in JOINTS) + "," + ",".join(
        f"qref_{n} [deg]" for n in JOINTS) + "\n" + "\n".join(
        ",".join(repr(float(v)) for v in [row["t"], *(row[f"q_{n}"] for n in JOINTS),
                                   *(np.degrees(row[f"qref_{n}"]) for n in JOINTS)])
        for row in degrees.to_pylist())
    (tmp_path / "deg.csv").write_text(text)
    expected = run_targets(str(simulated[0]), model).band("qref")[1]
    for other in ("run.parquet", "deg.csv"):
        got = run_targets(str(tmp_path / other), model).band("qref")[1]
        assert np.allclose(got, expected, rtol=1e-14, atol=0), other


def test_runs_without_targets_or_measured_torques_add_nothing(tmp_path):
    """A trajectory of q only: no comparison section, no target plot."""
    from robodyn.reports.robot_report import report

    t = np.linspace(0, 1, 101)
    (tmp_path / "q.csv").write_text("t,q_shoulder,q_elbow\n" + "\n".join(
        f"{v:.17g},{np.sin(v):.17g},{np.cos(v):.17g}" for v in t))
    made = report("two_link_arm", str(tmp_path / "r.md"), trajectory=str(tmp_path / "q.csv"))
    assert made.targets is None and not made.trajectory.groups
    text = (tmp_path / "r.md").read_text()
    assert "## Recorded run" not in text and "## Simulate run" not in text
    assert not {p.stem for p in (tmp_path / "r-plots").iterdir()} & RUN_PLOTS


@pytest.fixture(scope="session")
def hostile_run(hostile, tmp_path_factory):  # type: ignore[no-untyped-def]
    """The hostile robot's trajectory with measured torques and targets added, and its
    reports as HTML and Markdown."""
    from robodyn.reports.robot_report import report

    urdf, trajectory = hostile
    lines = trajectory.read_text().splitlines()
    names = [name.removeprefix("q_") for name in lines[0].split(",")[1:]]
    header = lines[0] + "," + ",".join(f"tau_{n}" for n in names) + "," + ",".join(
        f"qref_{n}" for n in names)
    rows = [row + "," + ",".join(["1.5"] * len(names)) + "," + ",".join(["0.25"] * len(names))
            for row in lines[1:]]
    folder = tmp_path_factory.mktemp("hostile-run")
    run = folder / "run.csv"
    run.write_text("\n".join([header, *rows]) + "\n")
    from robodyn.reports.pages import write_report

    made = report(str(urdf), trajectory=str(run))
    with support_plots.shared():  # the Markdown page's plots are the HTML page's
        for page in ("hostile.html", "hostile.md"):
            write_report(made, str(folder / page), [str(urdf), str(run)])
    return folder / "hostile.html", folder / "hostile.md"


def test_names_in_the_run_plots_and_tables_stay_text(hostile_run):
    """A joint named with markup and mathtext: escaped in the comparison table of both
    pages, and the run plots are valid SVG with no element from it."""
    from html import escape

    html = hostile_run[0].read_text()
    assert "<b>" not in html
    section = html[html.index('<section id="measured">'):html.index('<section id="targets">')]
    assert section.count(f"<td>{escape(EVIL_JOINT)}</td>") == 2  # both tables
    for key in RUN_PLOTS:
        svg = (hostile_run[1].parent / "hostile-plots" / f"{key}.svg").read_text()
        tags = {e.tag.rsplit("}", 1)[-1] for e in ET.fromstring(svg).iter()}
        assert "b" not in tags and "script" not in tags
    markdown = hostile_run[1].read_text()
    assert "<b>" not in markdown and "&lt;b&gt;elbow&lt;/b&gt;" in markdown


def test_run_plots_are_drawn_in_the_browser(browser, hostile_run):
    """Chromium draws the two run plots with pixels in them."""
    from browser import drawn_fraction

    with browser.page() as page:
        page.open(hostile_run[0])
        for key in RUN_PLOTS:
            (box,) = page.box(f"#plot-{key} svg")
            assert box["width"] > 300 and box["height"] > 100, key
            assert drawn_fraction(page.screenshot(box)) > 0.01, key


MAKE = """
import sys
from robodyn.reports.pages import write_report
from robodyn.reports.robot_report import report

write_report(report("two_link_arm", trajectory=sys.argv[2]), sys.argv[1], [sys.argv[2]])
"""  # as `simulated` makes its pages


def test_reports_of_a_run_are_byte_identical_across_processes(simulated, tmp_path):
    """The same run's report made by another Python process (its own hash seed, none of
    this one's state) as by this one: the same bytes, page and plots."""
    child = subprocess.run([sys.executable, "-c", MAKE, "r.md", str(simulated[0])],
                           cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                           timeout=600)
    assert child.returncode == 0, child.stderr.decode(errors="replace")
    here = simulated[3].parent
    outputs = [{p.relative_to(folder): p.read_bytes()
                for p in sorted([folder / "r.md", *(folder / "r-plots").glob("*")])}
               for folder in (tmp_path, here)]
    assert set(tmp_path.rglob("*")) == {tmp_path / "r.md", tmp_path / "r-plots",
                                        *(tmp_path / "r-plots").glob("*")}
    assert outputs[0] == outputs[1]
    assert {p.stem for p in outputs[0] if p.suffix == ".svg"} >= RUN_PLOTS
    assert re.search(rb"RMS residual", outputs[0][Path("r.md")])
