"""`robodyn identify`'s summary as a table, Markdown or JSON."""

from __future__ import annotations

import json

import numpy as np

from robodyn.identification.result import (
    Identification,
    JointValues,
    LinkValues,
    Residuals,
)
from robodyn.identification.uncertainty import Spread
from robodyn.render.boxes import escaped, width

KEPT = "kept from the prior"
#: an undetermined value the fit still moved: its share of a combination the runs do
#: determine (a revolute chain's link mass with the previous link's moments), placed by
#: the prior's metric, not measured on its own
MOVED = "not determined alone: moved with a combination the runs determine"


def _n(value: float | None) -> str:
    """A number for people: 4 significant digits, — for none."""
    return "—" if value is None or not np.isfinite(value) else f"{value:.4g}"


def _pm(value: float, spread: Spread | None, i: int = 0, old: float | None = None) -> str:
    """An identified value with its standard error, or, where the runs do not determine
    it, that it kept the prior's value or moved only with a combination (no error
    claimed either way)."""
    if spread is None:
        return _n(value)
    if not spread.determined[i]:
        moved = old is not None and _n(old) != _n(value)
        return f"{_n(value)} ({MOVED if moved else KEPT})"
    return f"{_n(value)} ± {_n(spread.error[i])}"


def _change(pair: tuple[float, float], spread: Spread | None) -> str:
    """"URDF → identified ± σ"."""
    return f"{_n(pair[0])} → {_pm(pair[1], spread, old=pair[0])}"


def _vector(pair: tuple[tuple[float, ...], tuple[float, ...]], spread: Spread | None) -> str:
    """"x y z → x ± σ, y ± σ, z (kept from the prior)"."""
    return (" ".join(map(_n, pair[0])) + " → "
            + ", ".join(_pm(v, spread, i, pair[0][i]) for i, v in enumerate(pair[1])))


def _joint_row(v: JointValues) -> list[str]:
    spread = v.spread
    return [v.name, _n(v.noise),
            *(_change(getattr(v, kind), getattr(spread, kind) if spread else None)
              for kind in ("viscous", "coulomb", "armature", "offset"))]


def _link_row(v: LinkValues) -> list[str]:
    spread = v.spread
    return [v.name, _change(v.mass, spread.mass if spread else None),
            _vector(v.com, spread.com if spread else None),
            _vector(v.principal, spread.principal if spread else None),
            _n(v.least_eigenvalue), ", ".join(v.carries) or "—"]


Tables = list[tuple[str, list[list[str]], list[str]]]


def summary_tables(found: Identification) -> Tables:
    """The summary's tables: title, rows, headings."""
    def residual(part: Residuals) -> list[list[str]]:
        return [[name, _n(part.rms_before[j]), _n(part.rms_after[j]),
                 _n(part.peak_before[j]), _n(part.peak_after[j])]
                for j, name in enumerate(found.joints)]

    heads = ["joint", "RMS before", "RMS after", "peak before", "peak after"]
    base = [[b.words, _n(b.prior), f"{_n(b.least_squares)} ± {_n(b.standard_error)}",
             _n(b.consistent), "yes" if b.determined else "no (kept near the URDF)"]
            for b in found.base]
    return [
        (f"residual τ_meas − τ_model on the fit ({found.fit.samples} samples) [N·m]",
         residual(found.fit), heads),
        (f"residual on the held-out part ({found.validation}, {found.holdout.samples} "
         "samples) [N·m]", residual(found.holdout), heads),
        ("joints: URDF → identified ± standard error", [_joint_row(v) for v in
                                                         found.joint_values],
         ["joint", "noise σ", "damping b", "friction c", "armature", "offset"]),
        ("links: URDF → identified ± standard error (mass kg, COM m, principal moments "
         "kg·m²)", [_link_row(v) for v in found.links],
         ["link", "mass", "COM", "principal moments", "min eig J", "carries (fixed)"]),
        (f"base parameters (condition number {found.condition:.4g})", base,
         ["combination", "URDF", "least squares ± s.e.", "consistent fit", "determined"]),
    ]


def render_table(found: Identification) -> str:
    """Plain text tables."""
    out = [f"identify {found.robot}: {', '.join(found.runs)}"]
    for title, raw, names in summary_tables(found):
        heads, rows, _ = escaped(names, raw)  # measured as shown (a joint's escapes)
        widths = [max(width(h), *(width(r[i]) for r in rows)) if rows else width(h)
                  for i, h in enumerate(heads)]
        out += ["", title, "  ".join(_pad(h, w) for h, w in zip(heads, widths, strict=True))]
        out += ["  ".join(_pad(c, w) for c, w in zip(r, widths, strict=True)).rstrip()
                for r in rows]
    out += ["", f"± one standard error; '{KEPT}': the runs do not determine the value "
            f"and it kept the URDF's; '{MOVED.split(':')[0]}': it moved only as its share of "
            "a combination the runs determine (identification/uncertainty.py)"]
    out += [f"note: {n}" for n in found.notes] + _written(found)
    return "\n".join(out) + "\n"


def _escape(text: str) -> str:
    """Text safe in Markdown: no HTML tags or entities (a joint named <b>…</b> stays
    text), no table pipes."""
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace("|", "\\|"))


def render_markdown(found: Identification) -> str:
    """Markdown tables."""
    out = [f"# identify {_escape(found.robot)}", "",
           f"Runs: {_escape(', '.join(found.runs))}"]
    for title, rows, heads in summary_tables(found):
        out += ["", f"## {_escape(title)}", "", "| " + " | ".join(heads) + " |",
                "|" + " --- |" * len(heads)]
        out += ["| " + " | ".join(_escape(c) for c in r) + " |" for r in rows]
    out += ["", f"± one standard error; *{KEPT}*: the runs do not determine the value "
            f"and it kept the URDF's; *{MOVED.split(':')[0]}*: it moved only as its share "
            "of a combination the runs determine (identification/uncertainty.py).", ""]
    out += [f"- {_escape(line)}" for line in found.notes + _written(found)]
    return "\n".join(out) + "\n"


def render_json(found: Identification) -> str:
    """JSON, SI."""
    return json.dumps(found.as_dict(), indent=2, ensure_ascii=False) + "\n"


def _pad(text: str, size: int) -> str:
    """Text padded to `size` terminal cells."""
    return text + " " * (size - width(text))


def _written(found: Identification) -> list[str]:
    """The lines naming the files written."""
    return [f"wrote {what}: {path}" for what, path in found.outputs.items() if path]


RENDERERS = {"table": render_table, "md": render_markdown, "json": render_json}
