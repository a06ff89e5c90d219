"""render.fix: the report of `robodyn fix`: a real plan of ir6 with a mass written in
grams (the line of each value found in the text independently), and hand-made plans for
the refusals, the tally's plurals and what the corrected file still has."""

from __future__ import annotations

from robodyn.api import fix
from robodyn.checks.corrections import FIXABLE, Correction, Refusal, Scaled
from robodyn.checks.fix import Change, FixPlan
from robodyn.checks.rules import RULES
from robodyn.description.samples import samples_dir
from robodyn.findings import Finding, Severity
from robodyn.render.fix import render_fix_report


def line_of(text: str, needle: str, start: int = 0) -> int:
    """The 1-based line of the first `needle` in text from `start`."""
    return text[:text.index(needle, start)].count("\n") + 1


def test_a_mass_in_grams_is_reported_with_its_finding_and_change(tmp_path):
    """ir6 with the forearm's 2.3 kg written as 2300: the U002 finding at the forearm's
    <inertial>, its summary, the value's line and old → new, then the tally."""
    text = (samples_dir() / "ir6.urdf").read_text()
    grams = text.replace('<mass value="2.3"/>', '<mass value="2300"/>')
    assert grams != text
    path = tmp_path / "grams.urdf"
    path.write_text(grams)
    lines = render_fix_report(fix(str(path))).splitlines()
    after = grams.index('<link name="forearm_link"')
    inertial = line_of(grams, "<inertial>", after)  # the finding is at the <inertial>
    mass = line_of(grams, '<mass value="2300"/>')
    assert lines == [
        f"robodyn fix: {path}",
        f"U002 {RULES['U002'].name} at link 'forearm_link' (line {inertial}): the mass "
        "reads as grams: divided by 1000",
        f"  line {mass}: <mass value> 2300 → 2.3",
        "fixed 1 finding (1 value), 0 not fixed; the link rules find nothing else"]


def finding(rule: str, severity: Severity = Severity.ERROR, line: int | None = 7,
            link: str = "arm") -> Finding:
    return Finding("robot.urdf", rule, severity, link, "message", line=line)


def change(attribute: str, old: str, new: str, line: int, start: int) -> Change:
    return Change("arm", "inertia", attribute, old, new, line, "I003", "swapped",
                  (start, start + len(old)))


def plan(corrections, unfixed=(), remaining=()) -> FixPlan:  # type: ignore[no-untyped-def]
    return FixPlan("robot.urdf", b"", b"", "", "", list(corrections), list(unfixed),
                   list(remaining))


def test_every_change_refusal_and_what_remains():
    """Each correction with its changed values (plural counts), each refusal with its
    reason, and the findings left counted per severity with their rules."""
    correction = Correction(finding("I003"), "moments swapped", {("inertia", "ixx"):
                                                                   Scaled(0)})
    changes = [change("ixx", "0.3", "0.1", 9, 100), change("izz", "0.1", "0.3", 9, 120)]
    refused = Refusal(finding("G002", Severity.WARNING, line=None, link="hand"),
                      "the mesh is open")
    remaining = [finding("I004", Severity.WARNING), finding("U005", Severity.WARNING),
                 finding("I001")]
    lines = render_fix_report(plan([(correction, changes)], [refused], remaining)
                              ).splitlines()
    assert lines == [
        "robodyn fix: robot.urdf",
        f"I003 {RULES['I003'].name} at link 'arm' (line 7): moments swapped",
        "  line 9: <inertia ixx> 0.3 → 0.1",
        "  line 9: <inertia izz> 0.1 → 0.3",
        f"not fixed: G002 {RULES['G002'].name} at link 'hand': the mesh is open",
        "fixed 1 finding (2 values), 1 not fixed; the link rules still find 1 error, 2 "
        "warnings, 0 info (I001, I004, U005); robodyn check explains them"]


def test_nothing_to_fix_names_the_rules_fix_answers():
    """No finding fix answers: it says which rules it answers; the rest remains."""
    lines = render_fix_report(plan([], remaining=[finding("I004", Severity.INFO)])
                              ).splitlines()
    assert lines[-1] == (f"nothing to fix: no finding of {', '.join(FIXABLE)}; the link rules "
                         "still find 0 errors, 0 warnings, 1 info (I004); robodyn check "
                         "explains them")


def test_a_finding_of_no_rule_is_the_meshes_inertia():
    """--from-meshes answers findings of its own (no rule code): named as such."""
    correction = Correction(finding("from-meshes", line=None), "inertia of the mesh", {})
    lines = render_fix_report(plan([(correction, [])])).splitlines()
    assert lines[1] == "from-meshes inertia from meshes at link 'arm': inertia of the mesh"
    assert lines[-1] == "fixed 1 finding (0 values), 0 not fixed; the link rules find nothing else"
