"""identify's report (`identify --report FILE`): the verdict on the held-out part, the
residual tables, measured against predicted torque before and after, residual spectra,
and the parameter changes with their standard errors.

Built from the same blocks as `robodyn report` (`blocks.py`) and written by the same
machinery (`pages.py`: HTML as one self-contained page, Markdown with its SVG plots in
`FILE-plots/`, every file atomic and never over an input). Nothing in it depends on when
or how fast it was made (no wall time, no date), so the same runs give the same bytes.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from robodyn.identification.result import Identification, Residuals, Trace
from robodyn.render.identification import summary_tables
from robodyn.render.identification_plots import (
    BINS,
    joints_plot,
    links_plot,
    spectrum_plot,
    stride,
    torque_plot,
)
from robodyn.reports.blocks import Document, Facts, Paragraph, Plot, Section, Table, Verdict
from robodyn.reports.html import render_html
from robodyn.reports.markdown import render_markdown
from robodyn.reports.pages import format_of, safe_stem, write_files

TITLE = "robodyn identify"


def write_identification_report(found: Identification, output: str,
                                inputs: Iterable[str] = ()) -> None:
    """Write the report of an identification to `output` (.html, or .md with its plots).

    Raises:
        InputError: another suffix, or an output over an input.
    """
    target = Path(output)
    files = report_files(found, target.name, format_of(output))
    write_files(target.parent, files, inputs)


def report_files(found: Identification, page: str, fmt: str) -> dict[str, str]:
    """The report's files (relative path → text), the page last."""
    document = build_document(found)
    if fmt == "html":
        return {page: render_html([document])}
    text, plots = render_markdown(document, f"{safe_stem(Path(page).stem)}-plots")
    return {**plots, page: text}


def build_document(found: Identification) -> Document:
    """The report's document: verdict, residuals, torques, spectra, parameters, notes."""
    kinds = list(found.prismatic) or [False] * len(found.joints)
    tables = summary_tables(found)
    sections = [
        Section("residuals", "Residuals before and after", [
            Paragraph("τ_meas − τ_model per joint: before is the URDF's model (what "
                      "inverse --trajectory computes), after the identified one. The "
                      "held-out part was not fitted."),
            *(Table(heads, rows, "l" + "r" * (len(heads) - 1), title)
              for title, rows, heads in tables[:2])]),
        _torques(found, kinds),
        _spectra(found, kinds),
        _parameters(found, tables),
        Section("notes", "How it was identified", [
            Facts([("robot", found.source), ("runs", ", ".join(found.runs)),
                   ("held out", found.validation), ("solver", found.solver),
                   ("prior weight λ", f"{found.prior_weight:g}"),
                   ("condition number", f"{found.condition:.4g}")]),
            *(Paragraph(note) for note in found.notes)]),
    ]
    return Document(f"{TITLE}: {found.robot}", found.source, verdict(found), sections)


def verdict(found: Identification) -> Verdict:
    """Pass when the identified model's held-out RMS is at most the URDF's on every
    measured joint; warnings naming the joints where it is not."""
    part = found.holdout if found.holdout.samples else found.fit
    where = "held-out part" if found.holdout.samples else "fit (nothing held out)"
    measured = np.isfinite(part.rms_before)
    worse = [name for name, b, a, m in zip(found.joints, part.rms_before, part.rms_after,
                                           measured, strict=True) if m and a > b]
    ratio = part.rms_after[measured] / np.maximum(part.rms_before[measured], 1e-300)
    evidence = [f"{name}: RMS {b:.4g} → {a:.4g}" for name, b, a, m in zip(
        found.joints, part.rms_before, part.rms_after, measured, strict=True) if m]
    if worse:
        return Verdict("warnings", f"WARNINGS: the identified model is worse than the "
                       f"URDF's on the {where} for {', '.join(worse)}",
                       [f"{name}: the held-out residual grew; the run may not excite "
                        "what this joint's torque depends on" for name in worse], evidence)
    low, high = (float(ratio.min()), float(ratio.max())) if ratio.size else (1.0, 1.0)
    return Verdict("pass", f"IDENTIFIED: the {where}'s residual RMS is "
                   f"{100 * low:.0f}–{100 * high:.0f} % of the URDF's", [
                       f"{found.holdout.samples} held-out samples ({found.validation}), "
                       f"{found.fit.samples} fitted"], evidence)


def _torques(found: Identification, prismatic: list[bool]) -> Section:
    """Measured against predicted torque per joint, on the fit and on the held-out part."""
    section = Section("torques", "Measured and predicted torque")
    for key, name, part in _parts(found):
        trace = part.trace
        assert trace is not None
        section.blocks.append(Plot(
            f"torque-{key}", f"Measured and predicted torque, {name}",
            torque_plot(trace, found.joints, prismatic),
            f"Grey: measured; orange: the URDF's model; blue: the identified model; "
            f"{_drawn(trace, stride(len(trace.t)))}. Where the identified model explains "
            "the run, blue covers grey."))
    return section


def _spectra(found: Identification, prismatic: list[bool]) -> Section:
    """The residuals' amplitude spectra per joint, before and after."""
    section = Section("spectra", "Residual spectra")
    for key, name, part in _parts(found):
        trace = part.trace
        assert trace is not None
        section.blocks.append(Plot(
            f"spectrum-{key}", f"Amplitude spectrum of the residual, {name}",
            spectrum_plot(trace, found.joints, prismatic),
            "The one-sided amplitude spectrum |FFT| of τ_meas − τ_model (a sine of "
            "amplitude A shows as A; 0 Hz is the constant part), the samples "
            "interpolated onto the uniform grid of their median step; at most "
            f"{BINS} bins, each its largest amplitude. Orange: the URDF's model; blue: "
            "the identified one. What remains after is noise where it is flat; peaks "
            f"are what the model still misses. {_first(trace)}"))
    return section


def _parameters(found: Identification,
                tables: list[tuple[str, list[list[str]], list[str]]]) -> Section:
    """The parameter changes: plots and the summary's tables with standard errors."""
    blocks: list[Paragraph | Table | Plot] = [
        Paragraph("Values ± one standard error (the fit's posterior, "
                  "identification/uncertainty.py: the weighted least squares' covariance "
                  "carried through the prior to each quantity). 'kept from the prior' "
                  "marks a value the runs do not determine (its spread is at least half "
                  "the prior's) that kept the URDF's; 'not determined alone' one that "
                  "moved only as its share of a combination the runs determine. No error "
                  "is claimed for either."),
        Plot("links", "Link parameters, URDF → identified", links_plot(found),
             "Orange squares: the URDF; blue: identified with ±1σ bars, hollow where the "
             "runs do not determine the value alone."),
        Plot("joints", "Friction, armature and offset, URDF → identified",
             joints_plot(found),
             "Orange squares: the URDF (the rotor file's values where given); blue: "
             "identified with ±1σ bars, hollow where the runs do not determine it."),
    ]
    blocks += [Table(heads, rows, "l" + "r" * (len(heads) - 1), title)
               for title, rows, heads in tables[2:]]
    return Section("parameters", "Parameter changes", list(blocks))


def _parts(found: Identification) -> list[tuple[str, str, Residuals]]:
    """The parts with samples: key, words, residuals."""
    out = [("fit", "on the fitted runs", found.fit)]
    if found.holdout.samples:
        out.append(("holdout", f"on the held-out part ({found.validation})", found.holdout))
    return [p for p in out if p[2].trace is not None and len(p[2].trace.t)]


def _drawn(trace: Trace, every: int) -> str:
    """How a torque plot was drawn."""
    how = "every sample" if every == 1 else f"every {every}th sample"
    return f"{how} drawn. {_first(trace)}"


def _first(trace: Trace) -> str:
    """The share of the part shown, when it was cut."""
    if len(trace.t) >= trace.total:
        return ""
    return f"Only the first {len(trace.t)} of {trace.total} samples are kept for plots."
