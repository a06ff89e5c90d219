"""The xacro child's work, run in this process: the expansion with each element's file,
line and macro calls, the files read and xacro's warnings; reads outside the package,
oversized files and runaway expansions refused as located one-line failures; main's JSON
answer. Lines expected are those of the files written here."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from lxml import etree

from robodyn.description.packages import Sources
from robodyn.description.xacro import sandbox
from robodyn.description.xacro.sandbox import XacroFailure, expand, main

NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
TOP = f"""<robot name="r" {NS}>
  <xacro:property name="pi" value="3"/>
  <xacro:include filename="parts.xacro"/>
  <link name="base"/>
  <xacro:leg side="left"/>
</robot>
"""
PARTS = f"""<robot {NS}>
  <xacro:macro name="leg" params="side">
    <link name="${{side}}_thigh">
      <inertial/>
    </link>
  </xacro:macro>
</robot>
"""


def _line(text: str, needle: str) -> int:
    """The 1-based line of `text` holding `needle`."""
    return next(n for n, line in enumerate(text.splitlines(), 1) if needle in line)


def _robot(folder: Path, top: str = TOP, parts: str = PARTS) -> Path:
    (folder / "parts.xacro").write_text(parts)
    path = folder / "r.urdf.xacro"
    path.write_text(top)
    return path


def test_expansion_and_where_each_element_was_written(tmp_path):
    """The macro is expanded; each output element, in document order, points at the file
    and line of its start tag, and the macro-made ones at the call that made them."""
    path = _robot(tmp_path)
    answer = expand(path, Sources(), 10)
    root = etree.fromstring(answer["xml"].encode())
    assert [e.get("name") for e in root.iter("link")] == ["base", "left_thigh"]
    assert answer["files"] == [str(path.resolve()), str((tmp_path / "parts.xacro").resolve())]
    call = [0, _line(TOP, "<xacro:leg"), "leg"]
    assert answer["sources"] == [[0, 1, []], [0, _line(TOP, '"base"'), []],
                                 [1, _line(PARTS, "<link"), [call]],
                                 [1, _line(PARTS, "<inertial"), [call]]]
    assert answer["read"] == answer["files"]


def test_warnings_are_one_line_each(tmp_path):
    """xacro's warning about redefining `pi` comes back as one line, not on stderr."""
    answer = expand(_robot(tmp_path), Sources(), 10)
    assert len(answer["warnings"]) == 1
    assert answer["warnings"][0].startswith("redefining global symbol: pi")
    assert "\n" not in answer["warnings"][0]


def test_find_is_the_package_path_given(tmp_path):
    """$(find arm) is the folder given for the package arm, and an include through it is
    read and listed."""
    package = tmp_path / "arm"
    package.mkdir()
    (package / "parts.xacro").write_text(PARTS)
    top = tmp_path / "robot"
    top.mkdir()
    path = _robot(top, TOP.replace('filename="parts.xacro"', 'filename="$(find arm)/parts.xacro"')
                  .replace('name="base"', 'name="$(find arm)"'))
    answer = expand(path, Sources.of(package_paths={"arm": package}, environ={}), 10)
    assert f'<link name="{package.resolve()}"/>' in answer["xml"]
    assert str((package / "parts.xacro").resolve()) in answer["read"]


def test_an_include_outside_the_package_is_refused_at_its_line(tmp_path):
    """Including /etc/hostname is refused, reported at the <xacro:include>'s line of the
    robot file."""
    robot = tmp_path / "robot"
    robot.mkdir()
    path = _robot(robot, TOP.replace('filename="parts.xacro"', 'filename="/etc/hostname"'))
    with pytest.raises(XacroFailure) as info:
        expand(path, Sources(), 10)
    failure = info.value
    assert (failure.file, failure.line) == (str(path.resolve()), _line(TOP, "<xacro:include"))
    assert failure.message.startswith("reading /etc/hostname refused: outside the package "
                                      "paths and the folder of r.urdf.xacro")


def test_oversized_files_and_folders_are_refused(tmp_path, monkeypatch):
    """An include larger than MAX_FILE_BYTES (the robot file within it), or naming a
    folder, is refused saying why."""
    path = _robot(tmp_path, parts=PARTS + f"<!-- {'x' * len(TOP)} -->\n")
    monkeypatch.setattr(sandbox, "MAX_FILE_BYTES", len(TOP))
    with pytest.raises(XacroFailure, match=rf"^reading \S*/parts\.xacro refused: larger "
                                           f"than {len(TOP)} bytes$"):
        expand(path, Sources(), 10)
    monkeypatch.undo()
    (tmp_path / "folder.xacro").mkdir()
    path.write_text(TOP.replace("parts.xacro", "folder.xacro"))
    with pytest.raises(XacroFailure, match=r"^reading \S*/folder\.xacro refused: not a "
                                           "regular file$"):
        expand(path, Sources(), 10)


def test_runaway_expansions_hit_the_budgets(tmp_path, monkeypatch):
    """More elements processed than MAX_ELEMENTS, or past the deadline: refused, naming
    the budget."""
    path = _robot(tmp_path)
    monkeypatch.setattr(sandbox, "MAX_ELEMENTS", 3)
    with pytest.raises(XacroFailure, match=r"expansion exceeds 3 elements \(runaway macro\?\)"):
        expand(path, Sources(), 10)
    monkeypatch.undo()
    with pytest.raises(XacroFailure, match=r"expansion timed out \(runaway macro\?\)"):
        expand(path, Sources(), -1.0)


def test_malformed_xml_is_located_in_its_file(tmp_path):
    """An included file with a mismatched tag fails at that file's line."""
    path = _robot(tmp_path, parts=PARTS.replace("</link>", "</joint>"))
    with pytest.raises(XacroFailure) as info:
        expand(path, Sources(), 10)
    assert info.value.file == str((tmp_path / "parts.xacro").resolve())
    assert info.value.line == _line(PARTS, "</link>")
    assert info.value.message == "malformed XML: mismatched tag"


def _request(path: Path) -> dict:
    return {"path": str(path), "args": {}, "package_paths": {}, "ros_package_path": [],
            "timeout": 10.0, "memory": 1 << 30, "code": ""}


def test_main_answers_in_json(tmp_path, capsys):
    """main writes one JSON object: the expansion, or the error with its file, line and
    calls (here a macro's undefined property, inside the call at line 5)."""
    path = _robot(tmp_path)
    main(_request(path))
    answer = json.loads(capsys.readouterr().out)
    assert answer == expand(path, Sources(), 10)
    path = _robot(tmp_path, parts=PARTS.replace("${side}", "${sid}"))
    main(_request(path))
    error = json.loads(capsys.readouterr().out)
    assert error["file"] == str((tmp_path / "parts.xacro").resolve())
    assert error["line"] == _line(PARTS, "<link")
    assert "undefined property or name: name 'sid' is not defined" in error["error"]
    assert error["calls"] == [[str(path.resolve()), _line(TOP, "<xacro:leg"), "leg"]]
