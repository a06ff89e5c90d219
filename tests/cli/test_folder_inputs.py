"""A folder where a file belongs is an input error (exit 3, one line), for every option."""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from robodyn.cli import cli

Q = "0,0,0,0,0,0"


@pytest.mark.parametrize("args", [
    ["gravity", "ir6", "--q", Q, "--rotors", "x.csv"],
    ["gravity", "ir6", "--q", Q, "--srdf", "x.csv"],
    ["gravity", "ir6", "--state", "x.csv"],
    ["inverse", "ir6", "--state", "x.csv"],
    ["simulate", "ir6", "--q0", Q, "--duration", "0.01", "--dt", "0.001", "--controller",
     "none", "--reference", "x.csv"],
    ["check", "ir6", "--config", "x.csv"],
    ["gravity", "ir6", "--q", Q, "-o", "x.csv"],
    ["check", "ir6", "-o", "x.csv"],
])
def test_a_folder_given_as_a_file_is_an_input_error(tmp_path, monkeypatch, args):
    """click's own 'is a directory' was a usage error (exit 2) where every other bad
    file is exit 3: now the reader or writer says so, in one `Error:` line."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.csv").mkdir()
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 3, result.output
    assert result.stderr.startswith("Error: x.csv: ") and "folder" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
