"""reports/: the report of every sample robot and of a defective one, kept current.

The commands below (listed in reports/README.md) are run in a scratch copy of robots/
and tests/data/; every file they write must equal the one in reports/, and reports/ must
hold nothing else. `python -m pytest tests/e2e/test_reports.py --regenerate` rewrites
reports/. The comparison blanks what another machine may print otherwise and is no
content: the versions of robodyn and Pinocchio, residuals at the level of rounding
(exponents of −9 and below, which differ with the CPU and BLAS), and the coordinates
inside SVG plots (the plots' structure, titles and labels are compared). Byte-identical
output on one machine is tested in tests/render.
"""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

from click.testing import CliRunner

from robodyn.cli import cli

from support import ROOT, normalized

COORDINATE = re.compile(r"-?\d+\.\d+")


def stable(text: str) -> str:
    """A report's text without what differs between machines (see the module)."""
    text = normalized(text)
    return re.sub(r"<svg\b.*?</svg>", lambda m: COORDINATE.sub("#", m.group()), text,
                  flags=re.S)

REPORTS = ROOT / "reports"
ROBOTS = "robots tests/data/bad_arm.urdf"

#: The commands that make reports/, run from the repository's root.
COMMANDS = [
    f"robodyn check {ROBOTS} --fail-on never -o reports/index.md",
    f"robodyn check {ROBOTS} --fail-on never -o reports/html/index.html",
    'robodyn report robots/ir6.urdf --payload "5 kg" --payload-com "0 0 50 mm" '
    "-o reports/ir6-payload.md",
    "robodyn report robots/pendulum.urdf --trajectory tests/data/swing.csv "
    "-o reports/pendulum-swing.md",
]


def _files(folder: Path) -> dict[str, Path]:
    """Every file under a folder by its relative path, README.md left out."""
    return {str(p.relative_to(folder)): p for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name != "README.md"}


def test_reports_are_current(tmp_path, monkeypatch, regenerate):
    """Running the commands again gives reports/ exactly (--regenerate rewrites it)."""
    shutil.copytree(ROOT / "robots", tmp_path / "robots")
    shutil.copytree(ROOT / "tests" / "data", tmp_path / "tests" / "data")
    (tmp_path / "reports" / "html").mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    for command in COMMANDS:
        result = CliRunner().invoke(cli, shlex.split(command)[1:], catch_exceptions=False)
        assert result.exit_code == 0, (command, result.output)
    made = _files(tmp_path / "reports")
    if regenerate:
        for stale in set(_files(REPORTS)) - set(made):
            (REPORTS / stale).unlink()
        for name, path in made.items():
            (REPORTS / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path, REPORTS / name)
    kept = _files(REPORTS)
    assert sorted(kept) == sorted(made), "reports/ holds files no command makes, or lacks some"
    for name, path in made.items():
        ours = stable(path.read_text(encoding="utf-8"))
        assert stable(kept[name].read_text(encoding="utf-8")) == ours, name


def test_the_readme_lists_the_commands():
    """reports/README.md shows each command that makes the reports."""
    text = (REPORTS / "README.md").read_text(encoding="utf-8")
    for command in COMMANDS:
        assert f"    {command}\n" in text, command
