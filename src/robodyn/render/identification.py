"""`robodyn identify`'s summary as a table, Markdown or JSON."""

from __future__ import annotations

import json

import numpy as np

from robodyn.identification.result import Identification, Residuals
from robodyn.render.boxes import escaped, width


def _n(value: float) -> str:
    """A number for people: 4 significant digits, — for none."""
    return "—" if value is None or not np.isfinite(value) else f"{value:.4g}"


def _rows(found: Identification) -> list[tuple[str, list[list[str]], list[str]]]:
    """The summary's tables: title, rows, headings."""
    def residual(part: Residuals) -> list[list[str]]:
        return [[name, _n(part.rms_before[j]), _n(part.rms_after[j]),
                 _n(part.peak_before[j]), _n(part.peak_after[j])]
                for j, name in enumerate(found.joints)]

    heads = ["joint", "RMS before", "RMS after", "peak before", "peak after"]
    joints = [[v.name, _n(v.noise), *(f"{_n(a)} → {_n(b)}" for a, b in
                                      (v.viscous, v.coulomb, v.armature, v.offset))]
              for v in found.joint_values]
    links = [[v.name, f"{_n(v.mass[0])} → {_n(v.mass[1])}",
              " ".join(map(_n, v.com[0])) + " → " + " ".join(map(_n, v.com[1])),
              " ".join(map(_n, v.principal[0])) + " → " + " ".join(map(_n, v.principal[1])),
              _n(v.least_eigenvalue), ", ".join(v.carries) or "—"] for v in found.links]
    base = [[b.words, _n(b.prior), f"{_n(b.least_squares)} ± {_n(b.standard_error)}",
             _n(b.consistent), "yes" if b.determined else "no (kept near the URDF)"]
            for b in found.base]
    return [
        (f"residual τ_meas − τ_model on the fit ({found.fit.samples} samples) [N·m]",
         residual(found.fit), heads),
        (f"residual on the held-out part ({found.validation}, {found.holdout.samples} "
         "samples) [N·m]", residual(found.holdout), heads),
        ("joints: URDF → identified", joints,
         ["joint", "noise σ", "damping b", "friction c", "armature", "offset"]),
        ("links: URDF → identified (mass kg, COM m, principal moments kg·m²)", links,
         ["link", "mass", "COM", "principal moments", "min eig J", "carries (fixed)"]),
        (f"base parameters (condition number {found.condition:.4g})", base,
         ["combination", "URDF", "least squares ± s.e.", "consistent fit", "determined"]),
    ]


def render_table(found: Identification) -> str:
    """Plain text tables."""
    out = [f"identify {found.robot}: {', '.join(found.runs)}"]
    for title, raw, names in _rows(found):
        heads, rows, _ = escaped(names, raw)  # measured as shown (a joint's escapes)
        widths = [max(width(h), *(width(r[i]) for r in rows)) if rows else width(h)
                  for i, h in enumerate(heads)]
        out += ["", title, "  ".join(_pad(h, w) for h, w in zip(heads, widths, strict=True))]
        out += ["  ".join(_pad(c, w) for c, w in zip(r, widths, strict=True)).rstrip()
                for r in rows]
    out += [""] + [f"note: {n}" for n in found.notes] + _written(found)
    return "\n".join(out) + "\n"


def render_markdown(found: Identification) -> str:
    """Markdown tables."""
    out = [f"# identify {found.robot}", "", f"Runs: {', '.join(found.runs)}"]
    for title, rows, heads in _rows(found):
        out += ["", f"## {title}", "", "| " + " | ".join(heads) + " |",
                "|" + " --- |" * len(heads)]
        out += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
    out += [""] + [f"- {n}" for n in found.notes] + _written(found)
    return "\n".join(out) + "\n"


def render_json(found: Identification) -> str:
    """JSON, SI."""
    return json.dumps(found.as_dict(), indent=2, ensure_ascii=False) + "\n"


def _pad(text: str, size: int) -> str:
    """Text padded to `size` terminal cells."""
    return text + " " * (size - width(text))


def _written(found: Identification) -> list[str]:
    return [f"wrote {what}: {path}" for what, path in found.outputs.items() if path]


RENDERERS = {"table": render_table, "md": render_markdown, "json": render_json}
