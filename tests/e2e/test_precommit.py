"""The pre-commit hook: its manifest, and `pre-commit try-repo` on a throwaway repository.

`pre-commit try-repo REPO` installs the hook from REPO's HEAD plus its *tracked*
uncommitted changes (it makes a shadow commit of `git add -u`); untracked files are left
out. So the test commits a copy of exactly what `pip install .` needs from the working
tree into a throwaway repository and tries that: it tests the code on disk, committed or
not. pre-commit then builds a virtual environment and pip-installs robodyn into it.

Its dependencies (Pinocchio, numpy, scipy, cvxpy, …: ~45 s of unpacking from pip's
cache) are found on PYTHONPATH instead, from this test run's own environment with robodyn,
pip and setuptools left out: pip counts them as installed, so it installs only robodyn,
from the hook repository, as pre-commit would; the hook runs that robodyn. That the
dependencies install from pyproject.toml into a fresh environment is `.ci/run`'s own test.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest

from support import ROOT

HOOKS = ROOT / ".pre-commit-hooks.yaml"
NEEDED = ("pyproject.toml", "README.md", ".pre-commit-hooks.yaml", "src", "robots")


def installed() -> None:
    """Skip unless pre-commit (a test dependency) is installed."""
    if importlib.util.find_spec("pre_commit") is None:
        pytest.skip("pre-commit is a test dependency: pip install '.[test]'")


def test_manifest_is_valid_and_matches_robot_descriptions():
    """pre-commit accepts the manifest; the hook takes .urdf and .urdf.xacro files only
    (xacro macro files are not robots of their own)."""
    installed()
    from pre_commit import clientlib  # installed: an import error is a failure, not a skip

    (hook,) = clientlib.load_manifest(str(HOOKS))
    assert hook["id"] == "robodyn-check" and hook["language"] == "python"
    assert hook["entry"] == "robodyn check"
    files = re.compile(hook["files"])
    assert all(files.search(name) for name in ("arm.urdf", "urdf/ur5.urdf.xacro"))
    assert not any(files.search(name) for name in ("materials.xacro", "arm.urdf.bak",
                                                   "README.md"))


def git(*args: str, cwd: Path) -> None:
    """Run git quietly with a throwaway identity."""
    subprocess.run(["git", "-c", "user.name=robodyn tests", "-c", "user.email=tests@invalid",
                    "-c", "commit.gpgsign=false", *args], cwd=cwd, check=True,
                   capture_output=True)


@pytest.fixture
def repositories(tmp_path):
    """(hook repository: a commit of the working tree's installable files, a robot
    description repository with a good and a bad URDF staged)."""
    installed()
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    hook = tmp_path / "hook"
    hook.mkdir()
    for name in NEEDED:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, hook / name, ignore=shutil.ignore_patterns(
                "__pycache__", "*.egg-info", "*.pyc"))
        else:
            shutil.copy(source, hook / name)
    git("init", "-q", cwd=hook)
    git("add", ".", cwd=hook)
    git("commit", "-q", "-m", "robodyn as it is on disk", cwd=hook)
    robots = tmp_path / "description"
    (robots / "urdf").mkdir(parents=True)
    shutil.copy(ROOT / "robots" / "ir6.urdf", robots / "urdf" / "good.urdf")
    shutil.copy(ROOT / "tests" / "data" / "bad_arm.urdf", robots / "urdf" / "bad.urdf")
    git("init", "-q", cwd=robots)
    git("add", ".", cwd=robots)
    return hook, robots


# what pip or the hook must find in the hook's own environment, not in this one's
OWN = ("robodyn", "pip", "setuptools", "_distutils_hack", "wheel", "pkg_resources")


def dependencies(folder: Path) -> str:
    """A PYTHONPATH holding this environment's packages but robodyn (and pip's own tools):
    a folder of links to each site-packages entry, then the folders its .pth files add
    (PYTHONPATH folders' .pth files are not read: cmeel's puts Pinocchio on the path)."""
    folder.mkdir()
    paths = [str(folder)]
    for packages in map(Path, site.getsitepackages()):
        for entry in packages.iterdir():
            name = entry.name.split("-")[0].split(".")[0].lower()
            if entry.suffix != ".pth" and name not in OWN and entry.name != "__pycache__":
                (folder / entry.name).symlink_to(entry)
    paths += [entry for entry in sys.path if entry.startswith(tuple(site.getsitepackages()))
              and entry not in site.getsitepackages()]
    return os.pathsep.join(paths)


def try_repo(hook: Path, robots: Path, python_path: str,
             *files: str) -> subprocess.CompletedProcess:
    """`pre-commit try-repo HOOK robodyn-check --files FILES` in the description repo,
    its dependencies found on `python_path`."""
    # pip installs without byte-compiling the hook environment's packages (numpy, scipy,
    # matplotlib, …: much of the install's CPU time; PIP_COMPILE=0 is --no-compile, while
    # PIP_NO_COMPILE=1 would mean compile) and without asking for a newer pip
    env = {**os.environ, "PRE_COMMIT_HOME": str(robots.parent / "pre-commit-home"),
           "PRE_COMMIT_COLOR": "never", "PIP_COMPILE": "0",
           "PIP_DISABLE_PIP_VERSION_CHECK": "1", "PYTHONPATH": python_path}
    return subprocess.run([sys.executable, "-m", "pre_commit", "try-repo", str(hook),
                           "robodyn-check", "--files", *files], cwd=robots, env=env,
                          capture_output=True, text=True, timeout=1200)


@pytest.mark.slow
def test_try_repo_fails_on_a_bad_urdf_and_finds_nothing_in_a_good_one(repositories):
    """The hook, installed as pre-commit installs it, fails on bad.urdf (an I003 error)
    and finds nothing in good.urdf, checked in the same run (one run: try-repo builds
    its environment afresh each time, the whole cost of the test)."""
    hook, robots = repositories
    python_path = dependencies(robots.parent / "dependencies")
    run = try_repo(hook, robots, python_path, "urdf/bad.urdf", "urdf/good.urdf")
    assert run.returncode == 1, run.stdout + run.stderr
    assert "robodyn check" in run.stdout and "Failed" in run.stdout
    bad, good = run.stdout.split("urdf/bad.urdf\n")[1].split("urdf/good.urdf\n")
    assert "I003 error triangle-inequality" in bad
    assert good.startswith("  no findings\n") and "checked 2 files: 1 error" in good


def test_the_hooks_dependencies_path_offers_no_robodyn(tmp_path):
    """The PYTHONPATH the try-repo test gives the hook's environment has Pinocchio (from
    cmeel's folder) and numpy, but no robodyn, pip or setuptools: the robodyn the hook
    runs can only be the one pre-commit installed from the hook repository."""
    path = dependencies(tmp_path / "dependencies")
    code = ("import importlib.util as u; print([u.find_spec(n) is not None for n in "
            "('pinocchio', 'numpy', 'robodyn', 'pip', 'setuptools')])")
    found = subprocess.run([sys.executable, "-S", "-c", code], capture_output=True, text=True,
                           env={"PYTHONPATH": path}, check=True).stdout.strip()
    assert found == "[True, True, False, False, False]"
