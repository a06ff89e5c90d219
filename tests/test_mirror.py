"""tests/ mirrors src/robodyn: every module has its own unit tests where a reader looks.

The tests of `src/robodyn/<package>/<module>.py` are in `tests/<package>/test_<module>.py`
(or, for a module with several such files, `test_<module>_<aspect>.py`); a top-level
module's are in `tests/test_<module>.py`. Packages' `__init__` and `__main__` have none
of their own: their tests are those of what they gather and of the command line.
"""

from __future__ import annotations

from pathlib import Path

from support import ROOT

PACKAGE = ROOT / "src" / "robodyn"
TESTS = ROOT / "tests"


def modules() -> list[Path]:
    """Every module of src/robodyn that should have tests of its own."""
    return sorted(path.relative_to(PACKAGE) for path in PACKAGE.rglob("*.py")
                  if path.stem not in ("__init__", "__main__"))


def mirrored(module: Path) -> bool:
    """Whether tests/<package>/ holds test_<module>.py or test_<module>_*.py."""
    folder = TESTS / module.parent
    return ((folder / f"test_{module.stem}.py").is_file()
            or any(folder.glob(f"test_{module.stem}_*.py")))


def test_every_module_has_its_mirror_test_file():
    """No module of src/robodyn is without tests/<package>/test_<module>.py."""
    found = modules()
    assert len(found) > 150  # the walk found the package
    missing = [str(module) for module in found if not mirrored(module)]
    assert not missing, f"modules without a mirror test file: {missing}"


def test_every_mirror_folder_names_a_package():
    """A tests/ folder of unit tests is a package of src/robodyn (cli and e2e are the
    command-line runs; data holds inputs), so a mirror cannot drift to a stale name."""
    folders = {path.parent.relative_to(TESTS) for path in TESTS.rglob("test_*.py")}
    packages = {path.parent.relative_to(PACKAGE) for path in PACKAGE.rglob("__init__.py")}
    stale = {str(folder) for folder in folders - packages
             if folder.parts[0] not in ("e2e", "data")}
    assert not stale, stale
