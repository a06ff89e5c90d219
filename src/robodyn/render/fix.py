"""What `robodyn fix` did, in words: each change with the finding it answers, each
finding left alone with why, and what the corrected file still has."""

from __future__ import annotations

from typing import TYPE_CHECKING

from robodyn.checks.corrections import FIXABLE
from robodyn.checks.rules import RULES
from robodyn.findings import Finding

if TYPE_CHECKING:
    from robodyn.checks.fix import FixPlan


def render_fix_report(plan: FixPlan) -> str:
    """The report of a `checks.fix.FixPlan`, one line per change or refusal."""
    lines = [f"robodyn fix: {plan.path}"]
    for correction, changes in plan.corrections:
        lines.append(f"{_finding(correction.finding)}: {correction.summary}")
        lines += [f"  line {c.line}: <{c.element} {c.attribute}> {c.old} → {c.new}"
                  for c in changes]
    for refusal in plan.unfixed:
        lines.append(f"not fixed: {_finding(refusal.finding)}: {refusal.reason}")
    lines.append(_tally(plan))
    return "\n".join(lines) + "\n"


def _finding(finding: Finding) -> str:
    where = f" (line {finding.line})" if finding.line is not None else ""
    name = RULES[finding.rule].name if finding.rule in RULES else "inertia from meshes"
    return f"{finding.rule} {name} at link '{finding.subject}'{where}"


def _tally(plan: FixPlan) -> str:
    """'fixed 2 findings (7 values), 1 not fixed; still 1 error, 0 warnings …'."""
    fixed, values = len(plan.corrections), len(plan.changes)
    if not fixed and not plan.unfixed:
        head = f"nothing to fix: no finding of {', '.join(FIXABLE)}"
    else:
        head = (f"fixed {fixed} finding{'s' * (fixed != 1)} ({values} "
                f"value{'s' * (values != 1)}), {len(plan.unfixed)} not fixed")
    counts = {label: sum(f.severity.label == label for f in plan.remaining)
              for label in ("error", "warning", "info")}
    if not plan.remaining:
        return f"{head}; the link rules find nothing else"
    others = ", ".join(sorted({f.rule for f in plan.remaining}))
    return (f"{head}; the link rules still find {counts['error']} "
            f"error{'s' * (counts['error'] != 1)}, {counts['warning']} "
            f"warning{'s' * (counts['warning'] != 1)}, {counts['info']} info ({others}); "
            "robodyn check explains them")
