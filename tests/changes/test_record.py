"""`DiffResult`'s own logic: the renamed elements, and the exit code from the introduced
findings, --fail-on and the --fail-above quantities (docs/ci.md)."""

from __future__ import annotations

import re

import pytest

from robodyn.changes.record import QUANTITIES, DiffResult
from robodyn.findings import Finding, Severity

from support import ROOT


def _result(introduced: tuple[Severity, ...] = (), resolved: tuple[Severity, ...] = (),
            **fields) -> DiffResult:  # type: ignore[no-untyped-def]
    """A comparison of two robots with nothing measured, findings of these severities
    introduced and resolved, and `fields` set."""
    def made(severities: tuple[Severity, ...]) -> list[Finding]:
        return [Finding("new.urdf", "I003", s, "l1", "a finding") for s in severities]

    result = DiffResult("old.urdf", "new.urdf", ("new.urdf", "old.urdf"), [], {}, {}, [], [],
                        (1.0, 1.0), ([0.0] * 3, [0.0] * 3), {}, {}, {}, None,
                        made(introduced), made(resolved))
    for name, value in fields.items():
        setattr(result, name, value)
    return result


def test_renamed_keeps_only_the_pairs_whose_names_differ():
    """Links and joints paired under a new name are listed old → new; unchanged names and
    nothing else are left out."""
    result = _result(links={"base": "base", "arm": "upper_arm"},
                     joints={"j1": "j1", "elbow": "elbow_joint"})
    assert result.renamed == {"arm": "upper_arm", "elbow": "elbow_joint"}
    assert _result().renamed == {}


@pytest.mark.parametrize("fail_on, introduced, code", [
    ("error", (Severity.ERROR,), 1),
    ("error", (Severity.WARNING, Severity.INFO), 0),
    ("warning", (Severity.WARNING,), 1),
    ("warning", (Severity.INFO,), 0),
    ("info", (Severity.INFO,), 1),
    ("never", (Severity.ERROR,), 0),
    ("error", (), 0),
])
def test_exit_code_follows_the_introduced_findings_and_fail_on(fail_on, introduced, code):
    """1 when an introduced finding is at or above --fail-on, 0 below it or with never."""
    assert _result(introduced, fail_on=fail_on).exit_code() == code


def test_resolved_findings_never_fail():
    """A change that removes errors passes, whatever the threshold."""
    assert _result(resolved=(Severity.ERROR,) * 3, fail_on="info").exit_code() == 0


def test_an_exceeded_quantity_fails_even_with_fail_on_never():
    """A --fail-above quantity over its limit fails the diff, with no finding at all and
    with --fail-on never."""
    exceeded = [("gravity", 42.0, 10.0)]
    assert _result(exceeded=exceeded, fail_on="never").exit_code() == 1
    assert _result(exceeded=exceeded).exit_code() == 1


def test_the_quantities_are_those_docs_ci_names():
    """QUANTITIES are the three --fail-above names docs/ci.md documents."""
    text = (ROOT / "docs" / "ci.md").read_text()
    documented = set(re.findall(r"\*(gravity|peak-torque|payload-capacity)\*", text))
    assert set(QUANTITIES) == documented and len(QUANTITIES) == 3
