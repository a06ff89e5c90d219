"""`robodyn --help`: the command list from cli.SUMMARIES, without importing the commands."""

from __future__ import annotations

import subprocess
import sys

import click
import pytest

from robodyn.cli import COMMANDS, SUMMARIES, cli


def test_every_command_has_a_summary():
    """SUMMARIES names exactly the commands of the registry."""
    assert set(SUMMARIES) == set(COMMANDS)


@pytest.mark.parametrize("name", sorted(COMMANDS))
@pytest.mark.parametrize("limit", [20, 45, 60, 200])
def test_a_summary_is_the_commands_own_short_help(name, limit):
    """The listed line is what click makes of the command's docstring, at every width."""
    command = cli.get_command(click.Context(cli), name)
    assert command is not None
    listed = click.Command(name, help=SUMMARIES[name]).get_short_help_str(limit)
    assert listed == command.get_short_help_str(limit)


def test_the_listing_equals_clicks_own():
    """The group's help lists the commands as click's Group.format_commands would."""
    ctx = click.Context(cli, info_name="robodyn")
    for name in COMMANDS:  # click's own listing needs every command loaded
        cli.get_command(ctx, name)
    ours, clicks = click.HelpFormatter(width=100), click.HelpFormatter(width=100)
    cli.format_commands(ctx, ours)
    click.Group.format_commands(cli, ctx, clicks)
    assert ours.getvalue() == clicks.getvalue() != ""


def test_help_imports_no_command_module_numpy_or_pinocchio():
    """`robodyn --help` in a fresh interpreter loads no command module, numpy or
    Pinocchio (it is instant, and so is completing a command's name)."""
    code = ("import sys; from robodyn.cli import cli\n"
            "try:\n    cli(['--help'])\nexcept SystemExit:\n    pass\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "{'numpy', 'pinocchio'} or m.startswith('robodyn.cli.') or "
            "m.startswith('robodyn.calc')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"
