"""robodyn diff's output: the format from -o's suffix, no raw numpy warning from extreme
limits, a --fail-above percentage that is a real limit."""

from __future__ import annotations

import json
import warnings

import pytest
from click.testing import CliRunner

from robodyn.calc.diff import diff
from robodyn.cli import cli

BASE = """<?xml version="1.0"?>
<robot name="n">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 1 0"/><limit effort="10" velocity="1" lower="-1" upper="1"/></joint>
  <link name="l2"><inertial><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <axis xyz="1 0 0"/><limit effort="10" velocity="1" lower="-1" upper="1"/></joint>
</robot>
"""
J1_LIMIT = 'effort="10" velocity="1" lower="-1" upper="1"/></joint>\n  <link name="l2">'


def pair(tmp_path, new_limit: str) -> tuple[str, str]:
    """old.urdf (BASE) and new.urdf whose j1 has `new_limit` as its <limit> attributes."""
    old, new = tmp_path / "old.urdf", tmp_path / "new.urdf"
    old.write_text(BASE)
    assert J1_LIMIT in BASE
    new.write_text(BASE.replace(J1_LIMIT, J1_LIMIT.replace(
        'effort="10" velocity="1" lower="-1" upper="1"', new_limit)))
    return str(old), str(new)


def run(*arguments: str):
    """The CLI's result for `diff` with the arguments."""
    return CliRunner().invoke(cli, ["diff", "--samples", "16", *arguments])


@pytest.mark.parametrize("limit", [
    'effort="1e308" velocity="1" lower="-1" upper="1"',
    'effort="10" velocity="1" lower="0" upper="5e-324"',
])
def test_extreme_limits_raise_no_numpy_warning(tmp_path, limit):
    """An effort of 1e308 or a range of one subnormal: the diff (capacity included, with
    a payload) runs with warnings as errors, both ways round."""
    old, new = pair(tmp_path, limit)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for a, b in ((old, new), (new, old)):
            found = diff(a, b, samples=16, payload="1 kg")
            assert found.exit_code() == 0


@pytest.mark.parametrize(("suffix", "check"), [
    (".json", lambda text: json.loads(text)["command"] == "diff"),
    (".sarif", lambda text: json.loads(text)["version"] == "2.1.0"),
    (".md", lambda text: text.startswith("<!-- robodyn-diff -->")),
    (".txt", lambda text: text.startswith("robodyn diff ")),
])
def test_output_suffix_sets_the_format(tmp_path, suffix, check):
    """-o d.json is JSON, d.sarif SARIF, d.md the comment, d.txt the table."""
    old, new = pair(tmp_path, 'effort="20" velocity="1" lower="-1" upper="1"')
    target = tmp_path / f"d{suffix}"
    done = run(old, new, "-o", str(target))
    assert done.exit_code == 0, done.output
    assert check(target.read_text())


def test_unwritable_or_contradicting_suffix_is_a_usage_error(tmp_path):
    """-o d.xlsx: exit 2 listing the formats; --format md -o d.json: exit 2; nothing
    written."""
    old, new = pair(tmp_path, 'effort="20" velocity="1" lower="-1" upper="1"')
    done = run(old, new, "-o", str(tmp_path / "d.xlsx"))
    assert done.exit_code == 2 and "'.xlsx'" in done.output and "sarif (.sarif)" in done.output
    done = run(old, new, "--format", "md", "-o", str(tmp_path / "d.json"))
    assert done.exit_code == 2 and "--format md" in done.output
    assert not list(tmp_path.glob("d.*"))


@pytest.mark.parametrize("percent", ["1e400", "2e6", "1e7"])
def test_fail_above_must_be_a_real_limit(tmp_path, percent):
    """--fail-above "gravity 1e400%" (inf), 2e6 % or 1e7 %: one Error line naming the value
    as given, exit 3 (not "inf%")."""
    old, new = pair(tmp_path, 'effort="20" velocity="1" lower="-1" upper="1"')
    done = run(old, new, "--fail-above", f"gravity {percent}%")
    assert done.exit_code == 3, done.output
    assert done.output.startswith("Error: ") and done.output.count("\n") == 1
    assert f"'{percent}'" in done.output and "inf%" not in done.output


def chain(joints: int, last_mass: float) -> str:
    """A serial chain of revolute joints about y, each link 0.1 m on, the last heavier."""
    parts = ['<robot name="c"><link name="l0"/>']
    for i in range(1, joints + 1):
        mass = last_mass if i == joints else 1.0
        parts.append(f'<link name="l{i}"><inertial><origin xyz="0.1 0 0"/>'
                     f'<mass value="{mass}"/><inertia ixx="0.01" iyy="0.01" izz="0.01" '
                     'ixy="0" ixz="0" iyz="0"/></inertial></link>'
                     f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/>'
                     f'<child link="l{i}"/><origin xyz="0.1 0 0"/><axis xyz="0 1 0"/>'
                     '<limit effort="100" velocity="1" lower="-1" upper="1"/></joint>')
    return "".join(parts) + "</robot>"


def test_a_long_chain_shows_its_worst_pose_compactly(tmp_path):
    """10 joints: the table's and the comment's "at q" cells give 8 values and "… (2
    more; …)"; the JSON keeps all 10."""
    old, new = tmp_path / "old.urdf", tmp_path / "new.urdf"
    old.write_text(chain(10, 1.0))
    new.write_text(chain(10, 2.0))
    for fmt in ("table", "md"):
        done = run(str(old), str(new), "--format", fmt)
        assert done.exit_code == 0, done.output
        assert "… (2 more; --format json has all)" in done.output
        assert max(len(line) for line in done.output.splitlines()) < 200
    done = run(str(old), str(new), "--format", "json")
    worst = json.loads(done.output)["gravity"]["worst"]
    assert {len(w["q"]) for w in worst} == {10}


MASSLESS = """<robot name="m"><link name="base"/><link name="a"/>{b}
<joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.1 0 0"/>
<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""


def test_a_massless_robot_has_no_centre_and_the_json_stays_json(tmp_path):
    """Old: no link has mass (no centre of mass, a singular mass matrix); new: 1 kg at b.
    The JSON parses strictly (no NaN or Infinity: null), the table and comment show "–"
    and "∞" for them, and the headline no empty percentage."""
    old, new = tmp_path / "old.urdf", tmp_path / "new.urdf"
    old.write_text(MASSLESS.format(b='<link name="b"/>'))
    new.write_text(MASSLESS.format(b='<link name="b"><inertial><mass value="1"/><inertia '
                                     'ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" '
                                     'iyz="0"/></inertial></link>'))

    def refuse(constant: str) -> None:
        raise ValueError(f"not JSON: {constant}")

    data = json.loads(run(str(old), str(new), "--format", "json").output,
                      parse_constant=refuse)
    assert data["com"]["old"] == [None, None, None] and data["com"]["new"] == [0.1, 0, 0]
    assert data["condition"]["old"]["max"] is None and data["mass"]["new"] == 1.0
    for fmt in ("table", "md"):
        text = run(str(old), str(new), "--format", fmt).output
        assert "nan" not in text.lower() and "(–, –, –)" in text and "∞" in text
        assert "total mass 0 → 1 kg;" in text


@pytest.mark.parametrize("form", ["table", "md", "json", "github"])
def test_a_pybullet_object_diffs_in_every_format(tmp_path, form):
    """A one-link object (pybullet_data's cube, written here) made heavier: exit 0 in each
    format, the mass change shown, no gravity table or condition row, the note; JSON that
    reads back with null conditions."""
    cube = ('<robot name="cube"><link name="baseLink"><inertial><mass value="{}"/>'
            '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'
            '<collision><geometry><box size="1 1 1"/></geometry></collision></link></robot>')
    (tmp_path / "old.urdf").write_text(cube.format(1.0))
    (tmp_path / "new.urdf").write_text(cube.format(2.0))
    done = CliRunner().invoke(cli, ["diff", str(tmp_path / "old.urdf"),
                                    str(tmp_path / "new.urdf"), "--format", form])
    assert done.exit_code == 0, done.output
    if form == "json":
        data = json.loads(done.output)
        assert data["mass"] == {"old": 1.0, "new": 2.0, "delta": 1.0}
        assert data["condition"] == {"old": None, "new": None} and data["joints"] == []
        assert any("no moving joint" in note for note in data["notes"])
    elif form != "github":
        assert "no moving joint" in done.output and "cond M" not in done.output
        assert "Gravity torques" not in done.output and "baseLink" in done.output
