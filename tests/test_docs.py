"""The README: every command documented, every example's output the real one."""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import normalized

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
BLOCK = re.compile(r"```console\n(.*?)```", re.S)
INSTALL = "python -m pip install . && "


def examples(text: str) -> list[tuple[str, str]]:
    """(command, shown output) for every `$ ` line of the README's console blocks."""
    found = []
    for block in BLOCK.findall(text):
        for chunk in re.split(r"^\$ ", block, flags=re.M)[1:]:
            command, _, output = chunk.partition("\n")
            found.append((command, output))
    return found


def run_example(command: str) -> str:
    """What a user sees for an example command: stdout and stderr, and $? if echoed;
    `cat FILE | robodyn …` gives the file on stdin."""
    echo = command.endswith("; echo $?")
    command = command.removesuffix("; echo $?").removeprefix(INSTALL)
    stdin = None
    if command.startswith("cat ") and " | robodyn " in command:
        source, command = command.split(" | ", 1)
        stdin = Path(shlex.split(source)[1]).read_text(encoding="utf-8")
    argv = shlex.split(command)
    assert argv[0] == "robodyn", command
    result = CliRunner().invoke(cli, argv[1:], prog_name="robodyn", input=stdin)
    output = result.output + (f"{result.exit_code}\n" if echo else "")
    assert echo or result.exit_code == 0, output
    return output


@pytest.fixture
def in_scratch_copy(tmp_path, monkeypatch):
    """Examples run in a scratch folder holding the files they read."""
    shutil.copytree(ROOT / "tests" / "data", tmp_path / "tests" / "data")
    monkeypatch.chdir(tmp_path)


def test_readme_examples_show_their_real_output(in_scratch_copy, regenerate):
    """Each README example prints exactly what the README shows (--regenerate rewrites)."""
    text = README.read_text(encoding="utf-8")
    cases = examples(text)
    assert len(cases) >= 8
    if regenerate:
        def fill(match: re.Match) -> str:
            lines = []
            for chunk in re.split(r"^\$ ", match.group(1), flags=re.M)[1:]:
                command = chunk.partition("\n")[0]
                lines.append(f"$ {command}\n{run_example(command)}")
            return "```console\n" + "".join(lines) + "```"
        README.write_text(BLOCK.sub(fill, text), encoding="utf-8")
        return
    for command, shown in cases:
        assert normalized(run_example(command)) == normalized(shown), command


def test_readme_first_screen_has_install_run_and_test_commands():
    """The first screen: one install-and-run command on a sample robot, one test command."""
    first_screen = "\n".join(README.read_text(encoding="utf-8").splitlines()[:40])
    assert f"$ {INSTALL}robodyn inverse ir6" in first_screen
    assert '$ python -m pip install ".[test]" && python -m pytest' in first_screen


def test_ci_runs_the_readme_test_command():
    """.ci/run installs the test extra and runs the README's test command."""
    script = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert 'python -m pip install ".[test]"' in script and "python -m pytest" in script


@pytest.mark.parametrize("command", sorted(cli.commands))
def test_every_command_is_in_the_readme_tour(command):
    """Each robodyn command has an example in the README."""
    assert f"$ robodyn {command} " in README.read_text(encoding="utf-8")
