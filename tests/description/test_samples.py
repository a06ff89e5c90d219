"""description.samples: a ROBOT argument names a file, else a bundled robot."""

from __future__ import annotations

from pathlib import Path

import pytest

from robodyn.description.samples import resolve_robot, sample_robots, samples_dir
from robodyn.errors import NameNotFound

BUNDLED = {"ir6", "pendulum", "quadruped", "scara", "two_link_arm"}


def test_the_bundled_robots_are_the_robots_folder():
    assert set(sample_robots()) == BUNDLED
    assert all(path.parent == samples_dir() and path.is_file()
               for path in sample_robots().values())


def test_a_name_is_a_bundled_robot_unless_a_file_here_has_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert resolve_robot("ir6") == (samples_dir() / "ir6.urdf", ())
    (tmp_path / "ir6").write_text("<robot/>")
    path, notes = resolve_robot("ir6")
    assert str(path) == "ir6" and "not the bundled robot" in notes[0]
    # a path that does not exist is still a path: reading it says why it cannot be read
    assert resolve_robot("arms/arm.urdf") == (Path("arms/arm.urdf"), ())


def test_an_unknown_name_suggests_the_closest_robot(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(NameNotFound) as caught:
        resolve_robot("ir7")
    assert caught.value.message == "ROBOT: no file or bundled robot named 'ir7'"
    assert caught.value.hint.startswith("did you mean 'ir6'?")
    with pytest.raises(NameNotFound):  # a name too long to be a file: no OS error
        resolve_robot("x" * 5000)
