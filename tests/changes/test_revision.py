"""REV:path read from a real git repository made in the test's folder."""

from __future__ import annotations

import os

import pytest

from git_support import commit_files, git
from robodyn.changes.revision import materialise, split_spec
from robodyn.description.samples import samples_dir
from robodyn.errors import InputError

IR6 = (samples_dir() / "ir6.urdf").read_text()


@pytest.fixture
def repo(tmp_path):
    """Two commits of urdf/robot.urdf in a package (the second: a heavier forearm)."""
    root = tmp_path / "repo"
    commit_files(root, {"package.xml": "<package><name>arm</name></package>",
                        "urdf/robot.urdf": IR6, "README": "x"}, "first")
    commit_files(root, {"urdf/robot.urdf": IR6.replace('<mass value="2.3"/>',
                                                        '<mass value="4.6"/>')}, "second")
    return root


def test_split_spec():
    """REV:path splits; a name without a colon or an existing file does not."""
    assert split_spec("HEAD~1:urdf/robot.urdf") == ("HEAD~1", "urdf/robot.urdf")
    assert split_spec("robot.urdf") is None
    assert split_spec("ir6") is None


def test_the_file_at_a_revision_is_materialised_with_its_package(repo, tmp_path):
    """HEAD~1:path gives the first commit's bytes, the package's files beside it."""
    os.chdir(repo)
    path, top, _missing = materialise("HEAD~1:urdf/robot.urdf", tmp_path / "out")
    assert path.read_text() == IR6
    assert (path.parent.parent / "package.xml").is_file()
    assert top.resolve() == repo.resolve()
    newer, _top, _missing = materialise("HEAD:urdf/robot.urdf", tmp_path / "out2")
    assert '<mass value="4.6"/>' in newer.read_text()


@pytest.mark.parametrize("spec, words", [
    ("nosuchrev:urdf/robot.urdf", "no revision 'nosuchrev'"),
    ("HEAD~1:urdf/missing.urdf", "no file 'urdf/missing.urdf'"),
    ("HEAD~5:urdf/robot.urdf", "no revision 'HEAD~5'"),
])
def test_a_revision_or_path_that_does_not_exist_is_refused(repo, tmp_path, spec, words):
    """A missing revision or path: an InputError naming it."""
    os.chdir(repo)
    with pytest.raises(InputError, match=words) as info:
        materialise(spec, tmp_path / "out")
    assert "exit 1" not in str(info.value)  # git's quiet failure: no status number


def test_outside_a_repository_is_refused(tmp_path):
    """A REV:path where no repository holds the path: an InputError."""
    (tmp_path / "plain").mkdir()
    os.chdir(tmp_path / "plain")
    with pytest.raises(InputError, match="not a git repository"):
        materialise("HEAD:robot.urdf", tmp_path / "out")


def test_a_hostile_repository_config_runs_nothing(repo, tmp_path):
    """fsmonitor, hooks, a pager and a smudge filter set in .git/config never run."""
    marker = tmp_path / "ran"
    evil = f"sh -c 'touch {marker}'"
    for key, value in (("core.fsmonitor", evil), ("core.pager", evil),
                       ("filter.evil.smudge", evil), ("filter.evil.textconv", evil),
                       ("core.hooksPath", str(tmp_path / "hooks")),
                       ("diff.external", evil), ("core.sshCommand", evil)):
        git(repo, "config", key, value)
    (tmp_path / "hooks").mkdir()
    for hook in ("post-checkout", "pre-auto-gc", "reference-transaction"):
        (tmp_path / "hooks" / hook).write_text(f"#!/bin/sh\ntouch {marker}\n")
        os.chmod(tmp_path / "hooks" / hook, 0o755)
    commit_files(repo, {".gitattributes": "* filter=evil diff=evil\n"}, "attributes")
    marker.unlink(missing_ok=True)
    os.chdir(repo)
    path, _top, _missing = materialise("HEAD:urdf/robot.urdf", tmp_path / "out")
    assert '<mass value="4.6"/>' in path.read_text()
    assert not marker.exists()


def _drop_object(repo, spec):
    """Delete the loose object of `spec` (REV:path), as a partial or damaged clone lacks it."""
    blob = git(repo, "rev-parse", spec).strip()
    (repo / ".git" / "objects" / blob[:2] / blob[2:]).unlink()
    return blob


def test_an_object_the_repository_lacks_is_left_out(repo, tmp_path):
    """A blob git does not have (a partial clone's, a mirror's large file): materialised
    without it, and named as missing (it was a ValueError on ls-tree's "BAD" size)."""
    commit_files(repo, {"docs/mass_props.zip": "zip bytes"}, "a document")
    _drop_object(repo, "HEAD:docs/mass_props.zip")
    os.chdir(repo)
    done = materialise("HEAD:urdf/robot.urdf", tmp_path / "out")
    assert '<mass value="4.6"/>' in done.path.read_text()
    assert done.missing == ("docs/mass_props.zip",)
    assert not (tmp_path / "out" / "tree" / "docs" / "mass_props.zip").exists()
    assert (tmp_path / "out" / "tree" / "README").read_text() == "x"


def test_a_robot_file_whose_object_is_missing_is_refused(repo, tmp_path):
    """The robot file's own blob missing: an InputError that says so and why."""
    commit_files(repo, {"urdf/robot.urdf": IR6 + "\n"}, "third")
    _drop_object(repo, "HEAD:urdf/robot.urdf")
    os.chdir(repo)
    with pytest.raises(InputError, match=r"git has no object for urdf/robot\.urdf"):
        materialise("HEAD:urdf/robot.urdf", tmp_path / "out")
