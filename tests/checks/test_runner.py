"""Running check over files: structure findings, other files still checked, suppression."""

from __future__ import annotations

import pytest

from robodyn.checks.config import load_config
from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import RULES, expand
from robodyn.checks.runner import check_paths, find_urdfs
from robodyn.description.samples import samples_dir
from robodyn.errors import InputError
from robodyn.findings import Severity

from check_support import findings, line_of, only

BROKEN = {
    "malformed.urdf": ("<robot name='r'>\n<link name='a'>\n</robot>", "S002", 3),
    "entity.urdf": ('<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY e SYSTEM '
                    '"file:///etc/passwd">]>\n<robot name="r"><link name="&e;"/></robot>',
                    "S003", 2),
    "bomb.urdf": ('<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY a "lol"><!ENTITY b "&a;&a;&a;'
                  '&a;&a;&a;&a;&a;">]>\n<robot name="r"><link name="&b;"/></robot>', "S003", 2),
    "duplicate.urdf": ("<robot name='r'>\n<link name='a'/>\n<link name='a'/>\n</robot>",
                       "S004", 3),
    "text.urdf": ("<robot name='r'>\n<link name='a'>\n<inertial>\n<mass value='heavy'/>\n"
                  "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/>\n"
                  "</inertial></link></robot>", "S005", 4),
}


@pytest.mark.parametrize("name", sorted(BROKEN))
def test_unreadable_files_become_structure_findings(tmp_path, name):
    """Each broken file gives its structure finding with the right line; no exception."""
    text, rule, line = BROKEN[name]
    path = tmp_path / name
    path.write_text(text)
    (f,) = findings(str(path))
    assert (f.rule, f.severity, f.line) == (rule, Severity.ERROR, line)
    assert "root:" not in f.message  # /etc/passwd is never read


def test_every_structure_problem_is_reported_not_just_the_first(tmp_path):
    """Two bad numbers and a duplicate link: three findings."""
    path = tmp_path / "many.urdf"
    path.write_text("<robot name='r'><link name='a'><inertial><mass value='x'/>"
                    "<inertia ixx='y' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>"
                    "</link><link name='a'/></robot>")
    assert sorted(f.rule for f in findings(str(path))) == ["S004", "S005", "S005"]


def test_a_broken_mimic_is_reported_and_the_rest_checked(variant):
    """S004 for a mimic of a missing joint, and the links are still judged."""
    path = variant("ir6", '<joint name="wrist_3" type="continuous">',
                   '<joint name="wrist_3" type="continuous">\n    <mimic joint="ghost"/>',
                   '<mass value="2.3"/>', '<mass value="-2.3"/>')
    rules = {(f.rule, f.subject) for f in findings(path)}
    assert ("S004", "wrist_3") in rules and ("I001", "forearm_link") in rules


def test_a_broken_file_does_not_stop_the_others(tmp_path):
    """check over several files: the missing one is a finding, the good ones are checked."""
    good = str(samples_dir() / "ir6.urdf")
    report = check_paths([str(tmp_path / "missing.urdf"), good], CheckOptions())
    assert report.files[1] == good
    assert [f.rule for f in report.findings] == ["S001"]
    assert report.exit_code("error") == 1 and report.exit_code("never") == 0


def test_folders_are_searched_for_urdfs():
    """A folder argument expands to its *.urdf files, sorted."""
    found = find_urdfs([str(samples_dir())])
    assert [p.rsplit("/", 1)[-1] for p in found] == sorted(
        ["ir6.urdf", "pendulum.urdf", "quadruped.urdf", "scara.urdf", "two_link_arm.urdf"])


def test_robot_without_moving_joint_is_informational(variant):
    """S007: every joint fixed: an info finding, no error."""
    path = variant("pendulum", 'type="revolute"', 'type="fixed"')
    (f,) = [f for f in findings(path) if f.rule.startswith("S")]
    assert f.rule == "S007" and f.severity == Severity.INFO


def test_missing_position_limits(variant):
    """S008: a revolute joint without lower/upper."""
    path = variant("pendulum", '<limit lower="-3.14159" upper="3.14159" effort="10" '
                   'velocity="6"/>', '<limit effort="10" velocity="6"/>')
    (f,) = only(path, "S008")
    assert f.subject == "pivot" and f.severity == Severity.WARNING


def test_inline_comment_suppresses_a_rule_for_its_element(variant):
    """<!-- robodyn: ignore U002 --> inside the link silences that rule there only."""
    path = variant("ir6", '<mass value="2.3"/>',
                   '<mass value="2300"/><!-- robodyn: ignore U002 -->',
                   '<mass value="1.2"/>', '<mass value="1200"/>')
    assert [f.subject for f in only(path, "U002")] == ["wrist_1_link"]


def test_comment_before_an_element_suppresses_by_family(variant):
    """A comment right before <link> applies to it; families work as selectors."""
    path = variant("ir6", '<link name="forearm_link">',
                   '<!-- robodyn: ignore units -->\n  <link name="forearm_link">',
                   '<mass value="2.3"/>', '<mass value="2300"/>')
    assert only(path, "U002") == []


def test_select_and_ignore(variant):
    """select keeps only the named rules; ignore drops them."""
    path = variant("ir6", '<mass value="2.3"/>', '<mass value="-2.3"/>')
    assert {f.rule for f in findings(path, select=frozenset({"I001"}))} == {"I001"}
    assert only(path, "I001", ignore=frozenset(expand(["inertia"]))) == []


def test_per_file_ignores_match_globs(variant):
    """per-file-ignores apply to matching paths only."""
    path = variant("ir6", '<mass value="2.3"/>', '<mass value="-2.3"/>')
    assert only(path, "I001", per_file_ignores={"*/variant.urdf": frozenset({"I001"})}) == []
    assert only(path, "I001", per_file_ignores={"*/other.urdf": frozenset({"I001"})})


def test_expand_selectors():
    """Codes, prefixes, families and names select rules; an unknown one is refused."""
    assert expand(["I003"]) == {"I003"}
    assert expand(["payload"]) == {"P001", "P002", "P003"}
    assert expand(["triangle-inequality"]) == {"I003"}
    assert expand(["G"]) == {f"G00{i}" for i in range(1, 8)}
    with pytest.raises(ValueError):
        expand(["X999"])


def test_config_is_read_and_checked(tmp_path):
    """[tool.robodyn] keys map to options; unknown keys and rules are input errors."""
    config = tmp_path / "pyproject.toml"
    config.write_text('[tool.robodyn]\nselect = ["inertia"]\nfail-on = "warning"\n'
                      'samples = 4\ndensity-min = 20\n'
                      'per-file-ignores = { "legacy/*.urdf" = ["U"] }\n')
    settings = load_config(config)
    assert settings["select"] == {c for c in RULES if c.startswith("I")}
    assert settings["fail_on"] == "warning" and settings["samples"] == 4
    assert settings["density_min"] == 20.0
    assert settings["per_file_ignores"]["legacy/*.urdf"] == frozenset(expand(["U"]))
    config.write_text("[tool.robodyn]\nselekt = []\n")
    with pytest.raises(InputError, match="unknown key 'selekt'"):
        load_config(config)
    config.write_text('[tool.robodyn]\nignore = ["Z1"]\n')
    with pytest.raises(InputError, match="unknown rule"):
        load_config(config)


@pytest.mark.parametrize("effort, severity, words", [
    ("1e-320", Severity.WARNING, "effort limit 1e-320 N·m: below 1e-06 N·m"),
    ("1e-7", Severity.WARNING, "effort limit 1e-07 N·m: below 1e-06 N·m"),
    ("-5", Severity.WARNING, "effort limit -5 N·m: negative"),
    ("0", Severity.INFO, "effort limit 0 N·m: read as no limit"),
])
def test_an_implausible_effort_limit_is_flagged(variant, effort, severity, words):
    """S015: a moving joint's effort limit that is no plausible positive number."""
    path = variant("pendulum", 'effort="10"', f'effort="{effort}"')
    (f,) = only(path, "S015")
    line = line_of(path, '<joint name="pivot"')
    assert (f.subject, f.severity, f.line) == ("pivot", severity, line)
    assert words in f.message


@pytest.mark.parametrize("effort", ["10", "1e-6", "1e16"])
def test_a_plausible_effort_limit_is_not_flagged(variant, effort):
    """S015 is quiet for a real actuator's limit, 10⁻⁶ itself and the 1e16 'unlimited' idiom."""
    assert not only(variant("pendulum", 'effort="10"', f'effort="{effort}"'), "S015")


@pytest.mark.parametrize("old, new, kind, shown", [
    ('name="pivot"', 'name="pi\u202evot"', "joint", "pi\\u202evot"),
    ('name="pivot"', 'name="el\u009b2Jbow&#10;x"', "joint", "el\\x9b2Jbow\\nx"),
    ('<link name="bob">', '<link name="b&#9;ob">', "link", "b\\tob"),
])
def test_a_name_with_a_control_or_bidi_character_is_an_error(variant, old, new, kind, shown):
    """S016: a joint or link named with U+202E, a C1 control and a newline (a character
    reference), or a tab: an error naming the element, its name escaped, at its line."""
    replacements = [old, new] + (['<child link="bob"/>', '<child link="b&#9;ob"/>']
                                 if kind == "link" else [])
    path = variant("pendulum", *replacements)
    (f,) = only(path, "S016")
    assert f.severity == Severity.ERROR and f.line == line_of(path, new)
    assert f"{kind} '{shown}'" in f.message and f.subject is not None
    assert ("bidi" in f.message) == ("\u202e" in new)
    assert f.subject.replace("\n", "&#10;").replace("\t", "&#9;") == new.split('"')[1]


def test_printable_names_are_not_flagged(variant):
    """S016 is quiet for names of letters from any script, digits, spaces and punctuation."""
    path = variant("pendulum", 'name="pivot"', 'name="Gelenk ä-τ_1 (Ω) 关节"')
    assert not only(path, "S016")


@pytest.mark.parametrize("old, new, joint, words", [
    ('lower="-3.14159" upper="3.14159"', 'lower="1" upper="-1"', "pivot",
     "lower limit 1 rad above its upper limit -1 rad"),
])
def test_reversed_position_limits_are_an_error(variant, old, new, joint, words):
    """S017: a joint whose lower limit is above its upper one, at the joint's line; the
    pose check in every calculation would otherwise be the only sign of it."""
    path = variant("pendulum", old, new)
    (f,) = only(path, "S017")
    assert (f.subject, f.severity, f.line) == (joint, Severity.ERROR,
                                               line_of(path, '<joint name="pivot"'))
    assert words in f.message and "swap" in f.hint


def test_reversed_limits_hint_names_bullets_no_limit_convention(variant):
    """S017's hint does not only say swap: Bullet reads lower > upper as "no limit"
    (pybullet_data's cube_no_rotation slides x, y, z on lower="1" upper="-1"), and
    swapping would quietly bound such a joint to [-1, 1]; the hint says what then."""
    (f,) = only(variant("pendulum", 'lower="-3.14159" upper="3.14159"',
                        'lower="1" upper="-1"'), "S017")
    assert "swap" in f.hint and "Bullet" in f.hint and "no limit" in f.hint


@pytest.mark.parametrize("limits", ['lower="-1" upper="1"', 'lower="0.5" upper="0.5"'])
def test_ordered_or_equal_limits_are_not_reversed(variant, limits):
    """S017 is quiet for lower < upper and for lower == upper (a joint held in place)."""
    assert not only(variant("pendulum", 'lower="-3.14159" upper="3.14159"', limits), "S017")


def test_a_folder_search_skips_the_fragments_its_robots_include(tmp_path):
    """check FOLDER on a package whose robots include fragments (legs, transmissions,
    gazebo blocks: no top-level link) checks the robots only (talos_description gave 19
    errors on its fragments: no <link>, undefined macro arguments)."""
    xmlns = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
    (tmp_path / "robots").mkdir()
    (tmp_path / "urdf").mkdir()
    (tmp_path / "robots" / "arm.urdf.xacro").write_text(
        f'<robot name="arm" {xmlns}><xacro:include filename="$(find arm)/urdf/parts.urdf.xacro"/>'
        '<xacro:part name="a"/></robot>')
    (tmp_path / "urdf" / "parts.urdf.xacro").write_text(
        f'<robot name="arm" {xmlns}><xacro:macro name="part" params="name"><link name="${{name}}"/>'
        '</xacro:macro><transmission name="${name}_t"/></robot>')
    found = find_urdfs([str(tmp_path)])
    assert [p.rsplit("/", 1)[-1] for p in found] == ["arm.urdf.xacro"]
