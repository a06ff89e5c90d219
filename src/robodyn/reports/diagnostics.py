"""The diagnostics section: every dynamics check with its measured number, pass or fail."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from robodyn.render.plots import energy_plot, spectrum_plot
from robodyn.reports.blocks import Block, Paragraph, Plot, Section, Table
from robodyn.reports.verdict import pose

if TYPE_CHECKING:
    from robodyn.reports.record import RobotReport

#: (measured quantity, rule, what it is, the tolerance's key, how the number reads)
#: A residual this far below its tolerance is rounding: its digits, and which sampled
#: pose gives the largest, differ with the CPU, BLAS and library versions, so a report
#: shows "< tolerance / 1000" and no pose (byte-identical reports across installs; the
#: JSON evidence keeps the numbers and poses).
ROUNDING = 1e-3

ROWS = [
    ("asymmetry", "D001", "M(q) symmetric: M from RNEA columns vs its transpose",
     "exact", "relative"),
    ("crba_mismatch", "D001", "M from RNEA columns vs CRBA's M", "exact", "relative"),
    ("min_eigenvalue_negated", "D002", "M(q) positive definite: smallest eigenvalue", None,
     "[SI]"),
    ("condition", "D003", "condition number of M(q)", "condition", ""),
    ("kinetic_energy_error", "D004", "½ q̇ᵀ M q̇ vs Pinocchio's kinetic energy", "exact",
     "relative"),
    ("skew_residual", "D005", "Ṁ − 2C skew-symmetric: |N + Nᵀ| residual", "skew",
     "of |Ṁ| + |C|"),
    ("rnea_residual", "D006", "RNEA vs M q̈ + C q̇ + g", "exact", "relative"),
    ("static_residual", "D007", "static gravity: RNEA at rest vs g(q)", "exact", "relative"),
    ("zero_gravity_acceleration", "D008", "zero gravity: acceleration of a robot at rest",
     "still", "rad/s² or m/s²"),
    ("gravity_gradient_error", "D009", "gravity sign: g(q) vs ∂V/∂q", "gradient",
     "relative"),
    ("gravity_gradient_flipped", "D009", "… the same against −∂V/∂q (what a flipped sign "
     "would give)", None, "relative"),
]


def _result(report: RobotReport, rule: str, beyond: bool, judged: bool) -> tuple[str, str]:
    """The result cell and its row class for a rule."""
    severities = [f.severity.label for f in report.result.findings if f.rule == rule]
    if severities:
        worst = "error" if "error" in severities else severities[0]
        return f"{worst} ({rule})", worst
    if not judged:
        return "not judged", ""
    if beyond:
        return "beyond tolerance, not reported (rule deselected or suppressed)", "warning"
    return "pass", "pass"


def diagnostics_section(report: RobotReport, plots: bool) -> Section:
    """The measured numbers of D001–D011 with tolerances and poses, and their plots."""
    evidence = report.result.evidence
    section = Section("diagnostics", "Dynamics diagnostics")
    skipped = evidence.get("skipped", {})
    if "measured" not in evidence:
        reason = skipped.get("all") or "no model could be built: see the findings"
        section.blocks.append(Paragraph(f"Not run: {reason}.", "note"))
        return section
    count = len(evidence["poses"])
    section.blocks.append(Paragraph(
        f"Judged on Pinocchio's model with every joint independent, at {count} poses "
        "sampled within the joint limits (random q̇ and q̈ in [−1, 1] per joint). Each "
        "number is the worst over the samples, with the pose where it occurred."))
    if "identities" in skipped:
        section.blocks.append(Paragraph(skipped["identities"] + ".", "note"))
    section.blocks.append(_table(report, evidence))
    if plots:
        section.blocks.append(Plot(
            "spectrum", "Eigenvalues of M(q) at each sampled pose",
            spectrum_plot(evidence["spectrum"], report.options.condition_limit),
            "Each column of dots is one sampled pose; the blue line is the smallest "
            "eigenvalue (positive definite: above zero), the red dashed line the largest "
            "divided by the condition limit: the smallest must stay above it."))
    section.blocks += _energy(report, evidence, skipped, plots)
    return section


def _table(report: RobotReport, evidence: dict[str, Any]) -> Table:
    measured, where = evidence["measured"], evidence["where"]
    tolerances = evidence["tolerances"]
    identities = "identities" not in evidence.get("skipped", {})
    rows, classes = [], []
    for key, rule, what, tolerance_key, unit in ROWS:
        if key not in measured:
            continue
        value = measured[key]
        if key == "min_eigenvalue_negated":
            value, tolerance, beyond = -value, "> 0", value >= 0
        elif tolerance_key is None:
            tolerance, beyond = "(shows the test tells the signs apart)", False
        else:
            tolerance = f"≤ {tolerances[tolerance_key]:g}"
            beyond = value > tolerances[tolerance_key]
        judged = identities or rule in ("D002", "D003")
        cell, row_class = _result(report, rule, beyond, judged)
        if tolerance_key is None and key != "min_eigenvalue_negated":
            cell, row_class = "", ""
        shown = (f"{value:.3g}" + (f" {unit}" if unit else "")) if np.isfinite(value) \
            else "— (not finite)"  # e.g. ABA of a singular M
        at = pose(where.get(key))
        floor = tolerances[tolerance_key] * ROUNDING if tolerance_key else 0.0
        if tolerance_key != "condition" and abs(value) < floor:
            shown, at = f"< {floor:g}" + (f" {unit}" if unit else ""), "any (rounding)"
        rows.append([what, rule, shown, tolerance, at, cell])
        classes.append(row_class)
    gravity = evidence["gravity"]
    cell, row_class = _result(report, "D009", gravity[2] > 0, True)
    rows.append(["gravity direction: points down (world z up, REP 103)", "D009",
                 " ".join(f"{v:g}" for v in gravity) + " m/s²", "z component ≤ 0", "", cell])
    classes.append(row_class)
    rows += _coupled_rows(report, evidence, classes)
    return Table(["diagnostic", "rule", "measured (worst)", "tolerance", "at", "result"],
                 rows, "llrlll", row_classes=classes)


def _coupled_rows(report: RobotReport, evidence: dict[str, Any], classes: list[str]
                  ) -> list[list[str]]:
    coupled = evidence.get("coupled")
    if not coupled:
        return []
    where = evidence.get("coupled_where", {})
    rows = []
    if "coupled_min_eigenvalue_negated" in coupled:
        value = -coupled["coupled_min_eigenvalue_negated"]
        rows.append(["coupled model Gᵀ M G: smallest eigenvalue", "D011", f"{value:.3g} [SI]",
                     "> 0", pose(where.get("coupled_min_eigenvalue_negated")),
                     "pass" if value > 0 else "error (D002)"])
        classes.append("pass" if value > 0 else "error")
    if "coupled_condition" in coupled:
        value = coupled["coupled_condition"]
        limit = report.options.condition_limit
        rows.append(["coupled model Gᵀ M G: condition number", "D011", f"{value:.3g}",
                     f"≤ {limit:g}", pose(where.get("coupled_condition")),
                     "pass" if value <= limit else "warning (D003)"])
        classes.append("pass" if value <= limit else "warning")
    return rows


def _energy(report: RobotReport, evidence: dict[str, Any], skipped: dict[str, str],
            plots: bool) -> list[Block]:
    """The energy-drift run: its numbers and its plot."""
    options = report.options
    run = evidence.get("simulation")
    if run is None:
        reason = skipped.get("simulation", "not simulated")
        return [Paragraph(f"Energy drift (D010): {reason}.", "note")]
    cell, _ = _result(report, "D010", run.drift > options.drift_limit, True)
    blocks: list[Block] = [Table(
        ["energy-drift run", "value"],
        [["released from rest at", pose(evidence.get("simulation_start"))],
         ["integrator, step, duration", f"{options.integrator}, {options.dt:g} s, "
                                         f"{options.duration:g} s"],
         ["largest kinetic energy", f"{run.peak_kinetic:.4g} J"],
         ["drift: max |E(t) − E(0)| / largest kinetic energy", f"{run.drift:.3g}"],
         ["tolerance", f"{options.drift_limit:g}"],
         ["result (D010)", cell]], "lr")]
    if plots:
        blocks.append(Plot(
            "energy", "Energy over the drift simulation",
            energy_plot(run.time, run.kinetic, run.potential, options.drift_limit,
                        run.peak_kinetic),
            "Left: total, kinetic and potential energy of the unforced, frictionless run; "
            "the total should stay flat. Right: its drift relative to the largest kinetic "
            "energy, against the tolerance."))
    return blocks
