"""Every calculation command on every example-robot-data URDF: a number or a clear error.

No run may end in exit 4 (an internal error) or print a NaN; a refusal is exit 3 with
one `Error:` line. Each command runs at a random state within the limits.
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.api import load
from robodyn.cli import cli
from robodyn.errors import RobodynError

from support import corpus_dir

FILES = sorted(corpus_dir().rglob("*.urdf"))
COMMANDS = ["inverse", "forward", "gravity", "wrench", "joints"]


def _finite(value) -> bool:
    """Whether a JSON value holds only finite numbers (None for 'no limit' is fine)."""
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, list):
        return all(_finite(v) for v in value)
    return not isinstance(value, float) or math.isfinite(value)


@functools.cache
def _shape(path: Path) -> tuple[int, str] | None:
    """(joint count, the last joint's child link) of a corpus robot, loaded once for its
    five commands; None if it cannot load."""
    try:
        robot = load(str(path))
    except RobodynError:
        return None
    return len(robot.joints), robot.model.description.joint(robot.model.joints[-1].name).child


def _arguments(path: Path, command: str, rng) -> list[str]:
    """Arguments for one command at a random state, or [] if the robot cannot load."""
    shape = _shape(path)
    if shape is None:
        return ["gravity", str(path), "--q", "0"]  # must then fail with exit 3
    n, child = shape

    def vector(scale: float) -> str:
        return " ".join(repr(float(v)) for v in rng.uniform(-scale, scale, n))

    q = ["--q", vector(0.5)]
    frame = ["--frame", child]
    return {
        "inverse": ["inverse", str(path), *q, "--qd", vector(1), "--qdd", vector(2), "--terms",
                    "--matrices", *frame, "--force", "1 2 3"],
        "forward": ["forward", str(path), *q, "--qd", vector(1), "--tau", vector(3)],
        "gravity": ["gravity", str(path), *q, "--payload", "1 kg",
                    "--payload-frame", frame[1]],
        "wrench": ["wrench", str(path), *q, *frame, "--force", "1 2 3", "--moment", "0 1 0"],
        "joints": ["joints", str(path)],
    }[command]


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_every_command_on_every_corpus_robot_gives_a_number_or_a_clear_error(path, command,
                                                                             rng):
    """Exit 0 with finite JSON, or exit 3 with one Error line: never exit 4, never NaN."""
    args = _arguments(path, command, rng)
    result = CliRunner().invoke(cli, [*args, "--format", "json"])
    assert result.exit_code in (0, 3), (result.exit_code, result.stderr[-500:])
    if result.exit_code == 3:
        lines = result.stderr.strip().splitlines()
        assert lines[-1].startswith("Error: ") and "Traceback" not in result.stderr
        return
    data = json.loads(result.stdout)
    assert _finite({k: v for k, v in data.items() if k not in ("notes", "warnings")})
    if command == "inverse":
        total = sum(np.array(data[k]) for k in ("inertial", "coriolis", "gravity", "external",
                                                "friction"))
        scale = max(1.0, np.abs(data["tau"]).max())
        np.testing.assert_allclose(total, data["tau"], rtol=0, atol=1e-10 * scale)
