"""The diagnostics section: each measured number with its tolerance, pose and result,
on the two-link arm's check (its smallest eigenvalue against numpy's of Pinocchio's
CRBA at the sampled poses) and on hand-changed evidence and findings."""

from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file_result
from robodyn.description.load import load_description
from robodyn.findings import FileResult, Finding, Severity
from robodyn.model import build_model
from robodyn.reports import diagnostics
from robodyn.reports.blocks import Paragraph, Plot, Table
from robodyn.reports.diagnostics import diagnostics_section
from robodyn.reports.record import RobotReport

OPTIONS = CheckOptions(collect=True, samples=4, duration=0.05)


@pytest.fixture(scope="module")
def arm() -> RobotReport:
    """The two-link arm's check, everything collected."""
    return RobotReport(check_file_result("two_link_arm", OPTIONS), OPTIONS)


def _with(report: RobotReport, findings=(), **evidence) -> RobotReport:  # type: ignore[no-untyped-def]
    changed = copy.deepcopy(report.result.evidence)
    for key, value in evidence.items():
        changed[key] = value
    return replace(report, result=replace(report.result, findings=list(findings),
                                          evidence=changed))


def _rows(report: RobotReport) -> dict[str, tuple[list[str], str]]:
    table = next(b for b in diagnostics_section(report, False).blocks if isinstance(b, Table))
    return {row[0]: (row, cls) for row, cls in zip(table.rows, table.row_classes, strict=True)}


def test_smallest_eigenvalue_is_numpys_at_the_sampled_poses(arm):
    """The D002 row shows the smallest eigenvalue of M(q) over the poses (the negated
    measure turned back), > 0 its tolerance, the pose where it occurs, pass."""
    model = build_model(load_description("two_link_arm"))
    poses = arm.result.evidence["poses"]
    smallest = min(np.linalg.eigvalsh(pin.crba(model.model, model.data, np.asarray(q))).min()
                   for q in poses)
    row, cls = _rows(arm)["M(q) positive definite: smallest eigenvalue"]
    assert row[1:4] == ["D002", f"{smallest:.3g} [SI]", "> 0"] and row[4].startswith("q = (")
    assert (row[5], cls) == ("pass", "pass")


def test_results_follow_findings_tolerances_and_skips(arm):
    """A finding of the rule decides the cell (error over warning); a number beyond its
    tolerance without one says it was not reported; skipped identities are not judged,
    except D002 and D003 which need none."""
    rows = _rows(_with(arm, [Finding("a", "D003", Severity.WARNING, None, "m"),
                             Finding("a", "D003", Severity.ERROR, None, "m")]))
    assert rows["condition number of M(q)"][0][5] == "error (D003)"
    assert rows["condition number of M(q)"][1] == "error"
    measured = {**arm.result.evidence["measured"], "rnea_residual": 0.5}
    row, cls = _rows(_with(arm, measured=measured))["RNEA vs M q̈ + C q̇ + g"]
    assert row[2] == "0.5 relative" and cls == "warning"
    assert row[5].startswith("beyond tolerance, not reported")
    skipped = _rows(_with(arm, skipped={"identities": "mimic joints"}))
    assert skipped["RNEA vs M q̈ + C q̇ + g"][0][5] == "not judged"
    assert skipped["condition number of M(q)"][0][5] == "pass"


def test_the_flipped_sign_row_has_no_verdict(arm):
    """The gradient against −∂V/∂q only shows the test tells signs apart: its number
    (about 2 for a correct sign), no result."""
    row, cls = _rows(arm)["… the same against −∂V/∂q (what a flipped sign would give)"]
    assert row[3] == "(shows the test tells the signs apart)" and (row[5], cls) == ("", "")
    assert float(row[2].split()[0]) == pytest.approx(2.0, rel=1e-3)


def test_gravity_pointing_up_is_beyond_tolerance(arm):
    """World z up: gravity with a positive z component fails the direction row."""
    assert _rows(arm)["gravity direction: points down (world z up, REP 103)"][0][2:6] == [
        "0 0 -9.81 m/s²", "z component ≤ 0", "", "pass"]
    up = _rows(_with(arm, gravity=[0.0, 0.0, 9.81]))
    row, cls = up["gravity direction: points down (world z up, REP 103)"]
    assert row[2] == "0 0 9.81 m/s²" and cls == "warning"


def test_coupled_rows_judge_the_coupled_model(arm):
    """Mimic evidence adds the coupled model's eigenvalue (pass above 0) and condition
    number (warning above the limit)."""
    rows = _rows(_with(arm, coupled={"coupled_min_eigenvalue_negated": 0.25,
                                     "coupled_condition": 1e12}))
    eigen, cls = rows["coupled model Gᵀ M G: smallest eigenvalue"]
    assert eigen[1:4] == ["D011", "-0.25 [SI]", "> 0"] and (eigen[5], cls) == (
        "error (D002)", "error")
    condition, cls = rows["coupled model Gᵀ M G: condition number"]
    assert condition[3] == "≤ 1e+10" and (condition[5], cls) == ("warning (D003)", "warning")


def test_not_run_and_not_simulated_say_why(arm):
    """Without measured numbers the section is one note (the skip reason, else the
    findings); without a simulation, the energy part is a note."""
    assert diagnostics_section(RobotReport(FileResult("x", []), OPTIONS), True).blocks == [
        Paragraph("Not run: no model could be built: see the findings.", "note")]
    evidence = {k: v for k, v in arm.result.evidence.items() if k != "measured"}
    blocks = diagnostics_section(replace(arm, result=replace(arm.result, evidence={
        **evidence, "skipped": {"all": "a floating base"}})), True).blocks
    assert blocks == [Paragraph("Not run: a floating base.", "note")]
    evidence = {k: v for k, v in arm.result.evidence.items() if k != "simulation"}
    quiet = replace(arm, result=replace(arm.result, evidence={
        **evidence, "skipped": {"simulation": "a locked joint"}}))
    assert diagnostics_section(quiet, False).blocks[-1] == Paragraph(
        "Energy drift (D010): a locked joint.", "note")


def test_the_energy_run_and_plots(arm, monkeypatch):
    """The drift run's table shows its integrator and tolerance; with plots, the
    spectrum plot gets the spectrum and condition limit, the energy plot the run's
    energies and drift tolerance; without plots, there is none."""
    run = arm.result.evidence["simulation"]
    drawn = []
    monkeypatch.setattr(diagnostics, "spectrum_plot", lambda spectrum, limit: drawn.append(
        ("spectrum", spectrum is arm.result.evidence["spectrum"], limit)) or "<svg/>")
    monkeypatch.setattr(diagnostics, "energy_plot", lambda t, kinetic, potential, limit, peak:
                        drawn.append(("energy", t is run.time, limit, peak)) or "<svg/>")
    blocks = diagnostics_section(arm, True).blocks
    energy = blocks[-2]
    assert isinstance(energy, Table) and energy.rows[1][1] == "rk4, 0.001 s, 0.05 s"
    assert energy.rows[3][1] == f"{run.drift:.3g}" and energy.rows[5][1] == "pass"
    plots = [b for b in blocks if isinstance(b, Plot)]
    assert [p.key for p in plots] == ["spectrum", "energy"]
    assert drawn == [("spectrum", True, 1e10), ("energy", True, 1e-4, run.peak_kinetic)]
    assert not any(isinstance(b, Plot) for b in diagnostics_section(arm, False).blocks)
