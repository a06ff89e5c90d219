"""The example-robot-data corpus: known defects are reported, clean robots stay quiet.

Also keeps the per-rule counts in docs/rules.md current (`pytest --regenerate`).
"""

from __future__ import annotations

import collections
import re
from pathlib import Path

import pytest

from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import RULES
from robodyn.findings import Severity

from support import ROOT, changed_values

RULES_DOC = ROOT / "docs" / "rules.md"
CLEAN = ["panda.urdf", "solo12.urdf", "xarm7.urdf", "z1.urdf", "go2.urdf", "kinova.urdf",
         "so100.urdf", "ur3_robot.urdf", "ur10_robot.urdf", "talos_reduced.urdf",
         "g1_29dof_rev_1_0.urdf", "a1.urdf", "laikago.urdf", "solo.urdf"]
#: (file, rule, subject or None) from the measured defects in FIELD_NOTES.md
KNOWN = [
    ("ur5_robot.urdf", "U001", "wrist_1_link"),
    ("ur5_robot.urdf", "U001", "wrist_2_link"),
    ("ur5_robot.urdf", "U001", "wrist_3_link"),
    ("simple_humanoid.urdf", "U005", None),
    ("tiago.urdf", "U005", None),
    ("romeo.urdf", "I006", None),
    ("romeo.urdf", "D002", None),
    ("romeo_laas_small.urdf", "I002", None),
    ("romeo_small.urdf", "I003", None),
    ("allegro_left_hand.urdf", "I003", None),
    ("pr2.urdf", "I003", None),
    ("icub.urdf", "I004", "r_lower_leg"),  # zeroed leg tensors: point masses
    ("go1.urdf", "I003", "base"),
    ("alex_psyonic_hands.urdf", "I003", "LeftPsyonicAbilityBaseLink"),
    # measured against the meshes (docs/rules.md, benchmarks/mesh_calibration.py)
    ("alex_nub_hands.urdf", "G001", "leftNub"),  # centre of mass 1.5 m off the nub
    ("finger_edu.urdf", "G001", "finger_base_link"),
    ("romeo.urdf", "G006", "LHipPitchLink"),
    ("simple_humanoid.urdf", "G005", "BODY"),  # 27 kg in 4.1 m³
    ("romeo_laas_small.urdf", "S012", "torso"),  # file:///usr/Romeo/…: outside, not read
]


@pytest.fixture
def report(corpus_report):  # type: ignore[no-untyped-def]
    """The session's one check run over the whole corpus, default options."""
    return corpus_report


def _by_name(report):
    grouped = collections.defaultdict(list)
    for path, findings in report.by_file().items():
        grouped[Path(path).name].extend(findings)
    return grouped


@pytest.mark.parametrize("name, rule, subject", KNOWN)
def test_known_defect_is_reported(report, name, rule, subject):
    """Each defect measured in the field notes is found (at its element when named)."""
    found = [f for f in _by_name(report)[name] if f.rule == rule]
    assert found, f"{name}: no {rule}"
    if subject is not None:
        assert subject in {f.subject for f in found}
        finding = next(f for f in found if f.subject == subject)
        assert finding.line is not None


def test_welded_defect_is_told_apart(report):
    """go1's rank-one base tensor is welded to the world: a warning that says so."""
    (finding,) = [f for f in _by_name(report)["go1.urdf"] if f.subject == "base"]
    assert finding.severity == Severity.WARNING and "welded to the world" in finding.message


def test_point_mass_tensors_are_warnings_not_errors(report):
    """iCub's "zeroed" tensors (±1e-35…4e-18 kg·m²) are point masses: warnings, no error."""
    findings = _by_name(report)["icub.urdf"]
    assert not [f for f in findings if f.severity == Severity.ERROR]
    assert {"r_hip_pitch", "r_knee", "r_ankle_pitch", "neck_yaw"} <= {
        f.message.split("'")[1] for f in findings if f.rule == "I004"}


@pytest.mark.parametrize("name", CLEAN)
def test_clean_robot_gets_no_warning(report, name):
    """Robots with sound mass properties get no warning or error."""
    noisy = [f"{f.rule} {f.subject}" for f in _by_name(report)[name]
             if f.severity >= Severity.WARNING]
    assert noisy == []


def test_nothing_crashes_and_every_file_is_reported(report):
    """All ~69 files are checked in one run; each finding's rule is a known rule."""
    assert len(report.files) >= 60
    assert all(f.rule in RULES for f in report.findings)


def counts_table(report) -> str:
    """The Markdown table of findings per rule over the corpus."""
    per_rule = collections.Counter(f.rule for f in report.findings)
    files = collections.defaultdict(set)
    for f in report.findings:
        files[f.rule].add(Path(f.path).name)
    quiet = [path for path, fs in report.by_file().items()
             if not any(f.severity >= Severity.WARNING for f in fs)]
    noisy_clean = [n for n in CLEAN if any(f.severity >= Severity.WARNING
                                           for f in _by_name(report)[n])]
    lines = [f"{len(report.files)} files; {len(quiet)} get no warning or error. Of the "
             f"{len(CLEAN)} robots known to be clean ({', '.join(CLEAN)}), "
             f"{len(noisy_clean)} get a warning: a false-alarm rate of "
             f"{len(noisy_clean) / len(CLEAN):.0%}. All {len(KNOWN)} defects measured in "
             "FIELD_NOTES and against the meshes are reported.", "",
             "| rule | findings | files |", "| --- | ---: | ---: |"]
    lines += [f"| {code} {RULES[code].name} | {per_rule[code]} | {len(files[code])} |"
              for code in sorted(RULES) if per_rule[code]]
    return "\n".join(lines)


def test_rules_doc_counts_are_current(report, regenerate):
    """docs/rules.md shows the corpus counts of the current rules."""
    text = RULES_DOC.read_text(encoding="utf-8")
    pattern = re.compile(r"(<!-- corpus-counts:start -->\n).*?(<!-- corpus-counts:end -->)",
                         re.S)
    current = pattern.sub(lambda m: m.group(1) + counts_table(report) + "\n" + m.group(2),
                          text)
    if regenerate:
        RULES_DOC.write_text(current, encoding="utf-8")
        return
    assert text == current


@pytest.mark.parametrize("code", sorted(RULES))
def test_every_rule_is_documented(code):
    """docs/rules.md has a section for each rule with its code, name and severity."""
    rule = RULES[code]
    assert f"### {code} {rule.name} ({rule.severity.label})" in RULES_DOC.read_text(
        encoding="utf-8")


@pytest.fixture(scope="module")
def plans(corpus_files):  # type: ignore[no-untyped-def]
    """robodyn fix planned on every corpus file that loads, default settings."""
    from robodyn.checks.fix import plan_fixes
    from robodyn.errors import InputError

    planned = {}
    for path in corpus_files:
        try:
            planned[path] = plan_fixes(path, CheckOptions())
        except InputError:  # check reports it (S004); fix needs a file that loads
            continue
    return planned


def test_fix_on_the_corpus_changes_values_only_and_answers_every_finding(plans, report):
    """Over the corpus: every finding of a rule fix answers (in check's own report of the
    file) is fixed or refused with a reason; only <mass>/<inertia> values change; the
    re-check has none of the fixed."""
    from robodyn.checks.corrections import FIXABLE

    assert len(plans) >= 60
    checked = report.by_file()
    for path, plan in plans.items():
        before = checked[path]
        answered = [c.finding for c, _ in plan.corrections] + [r.finding for r in plan.unfixed]
        assert sorted((f.rule, f.subject) for f in before if f.rule in FIXABLE) == sorted(
            (f.rule, f.subject) for f in answered), path
        assert all(r.reason for r in plan.unfixed)
        changed_values(plan.original.decode(), plan.fixed.decode())
        fixed = {(c.finding.rule, c.finding.subject) for c, _ in plan.corrections}
        assert not fixed & {(f.rule, f.subject) for f in plan.remaining}


def test_fix_corrects_the_slight_corpus_defect_and_refuses_the_others(plans):
    """romeo_laas_small: LShoulderYaw_link's tensor, 0.18 % short of the triangle
    inequality, gets the nearest valid one; its other tensors, 4–23 % off, are refused;
    UR5's and iCub's findings are not of a kind fix answers: nothing changes."""
    by_name = {Path(path).name: plan for path, plan in plans.items()}
    romeo = by_name["romeo_laas_small.urdf"]
    assert [(c.finding.rule, c.finding.subject) for c, _ in romeo.corrections] == [
        ("I003", "LShoulderYaw_link")]
    assert {r.finding.subject for r in romeo.unfixed} == {
        "LElbowYaw_link", "body", "LHipPitch_link", "RHipPitch_link"}
    for name in ("ur5_robot.urdf", "icub.urdf"):
        plan = by_name[name]
        assert plan.corrections == plan.unfixed == [] and plan.fixed == plan.original
        assert plan.remaining and plan.exit_code("error") == 0
    fixed = sum(len(plan.corrections) for plan in plans.values())
    assert fixed == 1
