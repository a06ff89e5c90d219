"""The xacro child imports nothing from the robot's package or the working folder: a
module planted under the name of anything the child imports never runs."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import robodyn
from robodyn.description.packages import Sources
from robodyn.description.xacro import expansion as xacro_input
from robodyn.description.xacro.expansion import expand_xacro

from support import DATA

IR6 = DATA / "xacro" / "ir6.urdf.xacro"
CODE = str(Path(robodyn.__file__).resolve().parents[1])  # the folder holding robodyn/
_LIST_MODULES = "\nsys.stderr.write('\\nMODULES ' + ' '.join(sorted(sys.modules)) + '\\n')\n"


def _imported_modules(path: Path) -> set[str]:
    """The top-level names of every module the xacro child has loaded after expanding
    `path` (run as the sandbox runs it, then asked for sys.modules)."""
    request = {"path": str(path), "args": {}, "package_paths": {}, "ros_package_path": [],
               "timeout": 10.0, "memory": xacro_input.MEMORY_BYTES, "code": CODE}
    process = subprocess.run(
        [sys.executable, "-I", "-c", xacro_input._BOOTSTRAP + _LIST_MODULES, "11",
         str(xacro_input.MEMORY_BYTES)], input=json.dumps(request) + "\n",
        capture_output=True, text=True, timeout=60, env={}, cwd="/")
    assert process.returncode == 0 and '"xml"' in process.stdout, process.stderr[-500:]
    listed = process.stderr.rsplit("MODULES ", 1)[1].split()
    return {name.split(".")[0] for name in listed} - {"__main__"}


def _plant(folder: Path, names: set[str], markers: Path, package: bool) -> None:
    """A module (or package) per name in `folder` that, if imported, leaves a marker."""
    for name in names:
        code = (f"import os as _os\nopen(_os.path.join({str(markers)!r}, {name!r}), 'w')"
                ".close()\n")
        if package:
            (folder / name).mkdir(exist_ok=True)
            (folder / name / "__init__.py").write_text(code)
        else:
            (folder / f"{name}.py").write_text(code)


def test_the_module_list_covers_the_bootstrap_and_xacro():
    """The enumeration sees what the child really imports (so the next test is not empty)."""
    names = _imported_modules(IR6)
    assert {"json", "resource", "xacro", "robodyn", "ast", "xml"} <= names


@pytest.mark.parametrize("place", ["robot folder", "working folder"])
def test_planted_modules_never_run(tmp_path, monkeypatch, place):
    """A json.py, resource.py, ast.py … (every module the child imports) beside the xacro
    file, or as packages in the working folder, does not run; the expansion works."""
    robot, work, markers = tmp_path / "pkg", tmp_path / "work", tmp_path / "markers"
    for folder in (robot, work, markers):
        folder.mkdir()
    for source in IR6.parent.glob("ir6*.xacro"):
        shutil.copy(source, robot)
    names = _imported_modules(robot / IR6.name)
    _plant(robot if place == "robot folder" else work, names, markers,
           package=place == "working folder")
    monkeypatch.chdir(work)
    expansion = expand_xacro(robot / IR6.name, IR6.name, Sources.of(environ={}))
    assert sorted(p.name for p in markers.iterdir()) == []
    assert expansion.text.count("<link ") == 8


def test_the_child_gets_an_empty_environment(tmp_path, monkeypatch):
    """The child is started with no environment variable at all (not even PATH)."""
    seen: dict = {}
    real = subprocess.run

    def spy(command, **kwargs):  # type: ignore[no-untyped-def]
        seen.update(kwargs, command=command)
        return real(command, **kwargs)

    monkeypatch.setenv("SECRET_TOKEN", "hunter2")
    monkeypatch.setattr(subprocess, "run", spy)
    expand_xacro(IR6, IR6.name, Sources.of(environ={}))
    assert seen["env"] == {}
    assert Path(seen["cwd"]) != IR6.parent and not Path(seen["cwd"]).exists()
    assert "-I" in seen["command"][1:seen["command"].index("-c")]


def test_cwd_substitution_is_the_robot_folder(tmp_path):
    """$(cwd) still names the robot file's folder (the child's own folder is a temporary
    one nobody should see)."""
    path = tmp_path / "r.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    '<link name="$(cwd)"/></robot>')
    expansion = expand_xacro(path, path.name, Sources.of(environ={}))
    assert f'name="{tmp_path.resolve()}"' in expansion.text
