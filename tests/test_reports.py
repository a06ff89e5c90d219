"""reports/: Markdown reports of the sample robots, regenerated and compared here.

`python -m pytest tests/test_reports.py --regenerate` rewrites them.
"""

from __future__ import annotations

import shlex
from pathlib import Path

import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import normalized

REPORTS = Path(__file__).resolve().parents[1] / "reports"
UPRIGHT = "0, -90 deg, 90 deg, 0, 0, 0"

#: report file -> the robodyn arguments that produce it (with --format md)
COMMANDS = {
    "ir6-gravity-payload.md": ["gravity", "ir6", "--q", UPRIGHT, "--payload", "5 kg",
                               "--payload-com", "0 0 50 mm"],
    "ir6-inverse-terms.md": ["inverse", "ir6", "--q", UPRIGHT, "--qd", "1 1 1 1 1 1",
                             "--qdd", "2 2 2 2 2 2", "--terms"],
    "ir6-wrench.md": ["wrench", "ir6", "--q", UPRIGHT, "--frame", "tool0",
                      "--force", "0 0 -50", "--moment", "0 2 0"],
    "scara-gravity.md": ["gravity", "scara", "--q", "0, 90 deg, 100 mm, 0"],
    "two_link_arm-inverse-matrices.md": ["inverse", "two_link_arm", "--q", "30 deg, 45 deg",
                                         "--qd", "1 -1", "--qdd", "2 0", "--terms",
                                         "--matrices"],
    "pendulum-forward.md": ["forward", "pendulum", "--q", "60 deg", "--qd", "1",
                            "--tau", "2"],
}


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_report_is_current(name, regenerate):
    """Each report equals what robodyn prints for its command now."""
    result = CliRunner().invoke(cli, [*COMMANDS[name], "--format", "md"])
    assert result.exit_code == 0, result.output
    command = shlex.join(["robodyn", *COMMANDS[name], "--format", "md"])
    text = f"<!-- {command} -->\n" + result.stdout
    path = REPORTS / name
    if regenerate:
        path.write_text(text, encoding="utf-8")
    assert normalized(path.read_text(encoding="utf-8")) == normalized(text)


def test_every_report_has_a_command():
    """No stale report lingers in reports/ without the command that makes it."""
    assert {p.name for p in REPORTS.glob("*.md")} - {"README.md"} == set(COMMANDS)
