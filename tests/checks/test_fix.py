"""Planning fixes: each sure correction, re-checked clean; only the values change."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.checks.corrections import FIXABLE
from robodyn.errors import InputError

from check_support import findings
from support import changed_values

FOREARM_MASS = '<mass value="2.3"/>'
FOREARM = '<inertia ixx="0.0303723" ixy="0" ixz="0" iyy="0.0303723" iyz="0" izz="0.00184"/>'
UPPER = '<inertia ixx="0.13279" ixy="0" ixz="0" iyy="0.13279" iyz="0" izz="0.012705"/>'
SHOULDER = '<inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/>'
WRIST = '<inertia ixx="0.00192" ixy="0" ixz="0" iyy="0.00192" iyz="0" izz="0.00096"/>'


def fixed_file(plan, tmp_path: Path) -> str:
    """The plan's corrected bytes written to a file, for check to read."""
    path = tmp_path / "fixed.urdf"
    path.write_bytes(plan.fixed)
    return str(path)


def assert_rechecked_clean(plan, tmp_path: Path) -> list:
    """check (every rule, dynamics too) on the corrected file: no finding of the kinds fix
    answers but those it listed as not fixed; no finding at all on a corrected link."""
    found = findings(fixed_file(plan, tmp_path))
    corrected = {c.finding.subject for c, _ in plan.corrections}
    assert not [f for f in found if f.subject in corrected and f.rule[0] in "IUG"], found
    assert sorted((f.rule, f.subject) for f in found if f.rule in FIXABLE) == sorted(
        (r.finding.rule, r.finding.subject) for r in plan.unfixed)
    return found


def test_mass_in_grams_is_divided_back(variant, tmp_path):
    """U002: 2300 becomes 2.3 exactly, nothing else changes, check is clean again."""
    path = variant("ir6", FOREARM_MASS, '<mass value="2300"/>')
    plan = robodyn.fix(path)
    assert changed_values(Path(path).read_text(), plan.fixed.decode()) == [
        ("value", "2300", "2.3")]
    assert assert_rechecked_clean(plan, tmp_path) == []
    assert plan.remaining == [] and plan.exit_code("warning") == 0


def test_mass_and_inertia_in_grams_are_both_divided_back(variant, tmp_path):
    """U002 with the inertia in g·m²: mass and the three moments back to the sample's."""
    path = variant("ir6", FOREARM_MASS + "\n      " + FOREARM,
                   '<mass value="2300"/>\n      <inertia ixx="30.3723" ixy="0" ixz="0" '
                   'iyy="30.3723" iyz="0" izz="1.84"/>')
    plan = robodyn.fix(path)
    assert changed_values(Path(path).read_text(), plan.fixed.decode()) == [
        ("value", "2300", "2.3"), ("ixx", "30.3723", "0.0303723"),
        ("iyy", "30.3723", "0.0303723"), ("izz", "1.84", "0.00184")]
    assert assert_rechecked_clean(plan, tmp_path) == []


def test_inertia_in_kg_mm2_is_divided_back(variant, tmp_path):
    """U003: the upper arm's tensor in kg·mm² goes back to the sample's kg·m² values."""
    path = variant("ir6", UPPER, '<inertia ixx="132790" ixy="0" ixz="0" iyy="132790" '
                   'iyz="0" izz="12705"/>')
    plan = robodyn.fix(path)
    assert changed_values(Path(path).read_text(), plan.fixed.decode()) == [
        ("ixx", "132790", "0.13279"), ("iyy", "132790", "0.13279"),
        ("izz", "12705", "0.012705")]
    assert assert_rechecked_clean(plan, tmp_path) == []


def test_tensor_far_from_its_cylinder_is_recomputed_from_it(variant, tmp_path):
    """G002: 20× the shoulder's tensor becomes the uniform cylinder's, m(3r² + L²)/12 and
    m r²/2 for r = 0.06 m, L = 0.15 m, m = 3.7 kg."""
    path = variant("ir6", SHOULDER, '<inertia ixx="0.20535" ixy="0" ixz="0" iyy="0.20535" '
                   'iyz="0" izz="0.1332"/>')
    plan = robodyn.fix(path)
    ((correction, _),) = plan.corrections
    assert correction.finding.rule == "G002" and "collision cylinder" in correction.summary
    values = {a: float(new) for a, _, new in changed_values(Path(path).read_text(),
                                                            plan.fixed.decode())}
    m, r, length = 3.7, 0.06, 0.15
    assert values["ixx"] == values["iyy"] == pytest.approx(m * (3 * r * r + length**2) / 12,
                                                            rel=1e-6)
    assert values["izz"] == pytest.approx(m * r * r / 2, rel=1e-6)
    assert assert_rechecked_clean(plan, tmp_path) == []


def test_recomputed_tensor_is_written_in_the_inertial_axes(variant, tmp_path):
    """G002 on a link whose <inertial> and cylinder are both turned by rpy = (π/2, 0, 0):
    the tensor comes back in the <inertial> axes, axis of the cylinder along z."""
    path = variant("ir6", WRIST, '<inertia ixx="0.0384" ixy="0" ixz="0" iyy="0.0384" iyz="0" '
                   'izz="0.0192"/>')
    plan = robodyn.fix(path)
    values = {a: float(new) for a, _, new in changed_values(Path(path).read_text(),
                                                            plan.fixed.decode())}
    m, r, length = 1.2, 0.04, 0.12
    assert values == pytest.approx({"ixx": m * (3 * r * r + length**2) / 12,
                                    "iyy": m * (3 * r * r + length**2) / 12,
                                    "izz": m * r * r / 2}, rel=1e-6)
    assert assert_rechecked_clean(plan, tmp_path) == []


def test_slightly_broken_tensor_becomes_the_nearest_valid_one(variant, tmp_path):
    """I003 short by 0.8 % of J3: the nearest valid tensor, each moment moved ≤ 1 %."""
    path = variant("ir6", SHOULDER, SHOULDER.replace('izz="0.00666"', 'izz="0.0207"'))
    plan = robodyn.fix(path)
    ((correction, changes),) = plan.corrections
    assert correction.finding.rule == "I003"
    new = {c.attribute: float(c.new) for c in changes}
    assert {c.attribute for c in changes} == {"ixx", "iyy", "izz"}  # products stay 0
    moments = sorted([new["ixx"], new["iyy"], new["izz"]])
    assert moments[0] + moments[1] > moments[2]
    assert max(abs(a - b) for a, b in zip(moments, [0.0102675, 0.0102675, 0.0207],
                                          strict=True)) <= 0.01 * 0.0207
    assert_rechecked_clean(plan, tmp_path)


def test_slightly_negative_moment_becomes_the_nearest_valid_tensor(variant, tmp_path):
    """I002: the scara's quill (a rod) with its axial moment written slightly negative
    gets the nearest valid tensor: a rod again, J1 > 0 and J1 + J2 ≥ J3."""
    path = variant("scara", 'izz="0.00003"', 'izz="-0.00001"')
    assert [f.rule for f in findings(path) if f.subject == "quill"] == ["I002"]
    plan = robodyn.fix(path)
    assert [c.finding.rule for c, _ in plan.corrections] == ["I002"]
    moments = np.linalg.eigvalsh(_tensor(plan.fixed.decode(), "quill"))
    assert moments[0] > 0 and moments[0] + moments[1] >= moments[2]
    assert moments[2] == pytest.approx(0.004515, rel=0.01)
    assert_rechecked_clean(plan, tmp_path)


def test_nearest_tensor_that_check_would_call_implausible_is_taken_back(variant):
    """I002 from a product of inertia on a cylinder: the nearest valid tensor is a rod
    4 mm thick at 4.5e5 kg/m³, which check reports (U001: a rod's tensor, not grams), so
    nothing is written."""
    path = variant("ir6", WRIST, WRIST.replace('iyy="0.00192"', 'iyy="0.00096"').replace(
        'iyz="0"', 'iyz="0.000965"'))
    plan = robodyn.fix(path)
    assert plan.corrections == [] and plan.fixed == plan.original
    (refusal,) = plan.unfixed
    assert refusal.finding.rule == "I002" and "still report U001" in refusal.reason
    assert "the tensor is a thin rod's" in refusal.reason


def test_badly_broken_tensor_is_not_guessed(variant):
    """I003 short by a third: refused with the size of the move it would take."""
    path = variant("ir6", UPPER, '<inertia ixx="0.13279" ixy="0" ixz="0" iyy="0.13279" '
                   'iyz="0" izz="0.4"/>')
    plan = robodyn.fix(path)
    assert plan.corrections == [] and plan.fixed == plan.original
    (refusal,) = plan.unfixed
    assert refusal.finding.rule == "I003" and "more than the 1%" in refusal.reason
    assert plan.exit_code("error") == 1


@pytest.mark.parametrize("mass, inertia, reason", [
    ("0.2", '<inertia ixx="7e-7" ixy="0" ixz="0" iyy="8e-7" iyz="0" izz="9e-7"/>',
     "lighter than any robot link"),
    ("1000", '<inertia ixx="13.205" ixy="0" ixz="0" iyy="13.205" iyz="0" izz="0.8"/>',
     "placeholder"),
    ("2300", '<inertia ixx="30.6858" ixy="0" ixz="0" iyy="47.9358" iyz="0" izz="78.5833"/>',
     "the tensor is a thin plate's"),
])
def test_grams_reading_is_not_offered_when_something_argues_against_it(variant, mass,
                                                                       inertia, reason):
    """A sub-gram result, a round placeholder or a flat tensor: check says so (U001, not
    U002), and fix, with no grams finding to answer, changes nothing."""
    path = variant("ir6", FOREARM_MASS + "\n      " + FOREARM,
                   f'<mass value="{mass}"/>\n      {inertia}')
    (u001,) = [f for f in findings(path) if f.subject == "forearm_link" and f.rule == "U001"]
    assert reason in u001.message
    plan = robodyn.fix(path)
    assert [r for r in plan.unfixed if r.finding.rule == "U002"] == []
    assert plan.fixed == plan.original


def test_shapes_that_are_not_the_body_are_not_used(variant):
    """G002 with a collision cylinder far too small for the mass: refused, not recomputed."""
    path = variant("ir6", '<cylinder radius="0.06" length="0.15"/>',
                   '<cylinder radius="0.006" length="0.015"/>')
    plan = robodyn.fix(path)
    (refusal,) = plan.unfixed
    assert refusal.finding.rule == "G002" and "not the body's extent" in refusal.reason


def test_overlapping_shapes_are_not_added_up(variant):
    """G002 on a link of two overlapping boxes: the sum would count the overlap twice."""
    path = variant("ir6", SHOULDER + "\n    </inertial>",
                   SHOULDER.replace("0.0102675", "0.20535").replace("0.00666", "0.1332")
                   + "\n    </inertial>\n    <collision><geometry><box size=\"0.1 0.1 0.1\"/>"
                   "</geometry></collision>")
    plan = robodyn.fix(path)
    (refusal,) = plan.unfixed
    assert refusal.finding.rule == "G002" and "overlap" in refusal.reason


def test_correction_that_check_would_still_report_is_taken_back(variant):
    """U003 on a link whose collision cylinder is far wider than the body: the corrected
    tensor would be reported by G002, so the link keeps its values and the finding is
    listed with what check would say."""
    path = variant("ir6", UPPER, '<inertia ixx="132790" ixy="0" ixz="0" iyy="132790" '
                   'iyz="0" izz="12705"/>', 'radius="0.055" length="0.425"',
                   'radius="1.0" length="0.425"')
    assert [f.rule for f in findings(path) if f.subject == "upper_arm_link"] == ["U003"]
    plan = robodyn.fix(path)
    assert plan.corrections == [] and plan.fixed == plan.original
    (refusal,) = plan.unfixed
    assert refusal.finding.rule == "U003" and "still report G002" in refusal.reason


def test_several_defects_fixed_and_left_in_one_file(variant, tmp_path):
    """Grams, kg·mm² and a slight triangle violation fixed; a 40 %-short tensor left."""
    path = variant(
        "ir6", FOREARM_MASS, '<mass value="2300"/>',
        UPPER, '<inertia ixx="132790" ixy="0" ixz="0" iyy="132790" iyz="0" izz="12705"/>',
        SHOULDER, SHOULDER.replace('izz="0.00666"', 'izz="0.0207"'),
        'izz="0.01125"', 'izz="0.03"')
    plan = robodyn.fix(path)
    assert sorted(c.finding.rule for c, _ in plan.corrections) == ["I003", "U002", "U003"]
    assert [r.finding.subject for r in plan.unfixed] == ["base_link"]
    changed_values(Path(path).read_text(), plan.fixed.decode())
    assert_rechecked_clean(plan, tmp_path)


def test_formatting_comments_and_line_endings_are_kept(tmp_path):
    """CRLF, tabs, single quotes, attributes over several lines and a comment holding a
    fake <mass>: only the real value changes."""
    from support import sample

    text = sample("ir6").read_text().replace(
        FOREARM_MASS, "<!-- was <mass value=\"2300\"/> -->\n\t<mass\tvalue = '2300' />")
    text = text.replace(FOREARM, FOREARM.replace(' iyy', '\n\t\t iyy')).replace("\n", "\r\n")
    path = tmp_path / "crlf.urdf"
    path.write_bytes(text.encode())
    plan = robodyn.fix(str(path))
    assert changed_values(text, plan.fixed.decode()) == [("value", "2300", "2.3")]
    assert plan.fixed.count(b"\r\n") == text.count("\r\n")


def test_inline_suppression_and_ignore_keep_a_finding_from_being_fixed(variant):
    """A finding suppressed inline or ignored by the settings is not check's, nor fix's."""
    path = variant("ir6", FOREARM_MASS, '<!-- robodyn: ignore U002 -->\n      <mass value="2300"/>')
    assert robodyn.fix(path).corrections == []
    other = variant("ir6", FOREARM_MASS, '<mass value="2300"/>', name="other.urdf")
    assert robodyn.fix(other, ignore=frozenset({"U002"})).corrections == []


def test_clean_robot_has_nothing_to_fix():
    """A bundled robot: no change, an empty diff, exit 0."""
    plan = robodyn.fix("ir6")
    assert plan.corrections == plan.unfixed == [] and plan.diff() == ""
    assert plan.fixed == plan.original and plan.exit_code("warning") == 0


def test_xacro_and_broken_files_are_input_errors(tmp_path):
    """fix needs a URDF that loads: a xacro file or a broken one is an input error."""
    path = tmp_path / "arm.urdf.xacro"
    path.write_text('<robot name="a" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    '<xacro:property name="m" value="1"/><link name="a"/></robot>')
    with pytest.raises(InputError, match="fix edits URDF files") as raised:
        robodyn.fix(str(path))
    assert "xacro" in str(raised.value.hint)
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='a'><link name='a'></robot>")
    with pytest.raises(InputError, match="malformed"):
        robodyn.fix(str(broken))


def _tensor(text: str, link: str) -> np.ndarray:
    """A link's inertia tensor as the corrected text says, read by yourdfpy."""
    import io

    import yourdfpy

    robot = yourdfpy.URDF.load(io.BytesIO(text.encode()), load_meshes=False,
                               build_scene_graph=False)
    return np.asarray(robot.link_map[link].inertial.inertia)


def test_diff_splits_lines_at_line_feeds_only(variant):
    """A comment holding U+2028 or NEL (latin-1's byte 0x85, cp1252's "…") is one line
    of the file, as `patch` and the line numbers fix reports count them: the diff must not
    break it, nor mark its pieces "no newline at end of file"."""
    comment = "<!-- was 2300 g\u2028 weighed\x85 -->"
    path = variant("ir6", FOREARM_MASS, comment + '\n      <mass value="2300"/>')
    plan = robodyn.fix(path)
    [change] = plan.changes
    old, new = plan.original_text.split("\n"), plan.fixed_text.split("\n")
    start = change.line - 3  # three lines of context before the changed one
    expected = ([f"@@ -{start},7 +{start},7 @@"] + [" " + line for line in old[start - 1:start + 2]]
                + ["-" + old[change.line - 1], "+" + new[change.line - 1]]
                + [" " + line for line in old[change.line:change.line + 3]])
    assert plan.diff().split("\n")[2:-1] == expected
    assert "       " + comment in expected
