"""cli/options.py: the decorators hand frozen records to the commands, never a dict."""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from robodyn.calc.options import ContactOptions, LoadOptions, OutputOptions, StateOptions
from robodyn.cli.options import load_options, output_options, state_option, state_options

CLI = Path(__file__).resolve().parents[2] / "src" / "robodyn" / "cli"


def test_no_command_takes_an_options_dict():
    """No `dict[str, Any]` annotation and no `options["…"]` subscript anywhere in cli/."""
    found = []
    for path in sorted(CLI.glob("*.py")):
        text = path.read_text()
        found += [f"{path.name}: dict[str, Any]"] if "dict[str, Any]" in text else []
        for node in ast.walk(ast.parse(text)):
            if (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name)
                    and node.value.id == "options" and isinstance(node.slice, ast.Constant)
                    and isinstance(node.slice.value, str)):
                found.append(f"{path.name}:{node.lineno}: options[{node.slice.value!r}]")
    assert found == []


def test_the_decorators_build_frozen_records():
    """A command decorated as the real ones gets LoadOptions, StateOptions, OutputOptions
    holding what was typed, and they cannot be changed."""
    seen = {}

    @click.command()
    @state_options("q", "tau")
    @state_option
    @load_options
    @output_options
    def command(state: StateOptions, load: LoadOptions, output: OutputOptions) -> None:
        seen.update(state=state, load=load, output=output)

    result = CliRunner().invoke(command, ["--q", "0 30 deg", "--payload", "2 kg",
                                          "--no-friction", "-o", "out.json"])
    assert result.exit_code == 0, result.output
    assert seen["state"] == StateOptions(q="0 30 deg")
    assert seen["load"] == LoadOptions(payload="2 kg", friction=False)
    assert seen["output"] == OutputOptions(output="out.json")
    with pytest.raises(dataclasses.FrozenInstanceError):
        seen["load"].payload = "3 kg"  # type: ignore[misc]


def test_contact_normal_is_given_to_contacts_that_name_none():
    """--contact-normal reaches every contact without its own @normal."""
    record = ContactOptions.of(("a", "b@0,1,0"), "0 0.6, 0.8", 0.3)
    assert record == ContactOptions(("a@0,0.6,0.8", "b@0,1,0"), 0.3)
    assert ContactOptions().mu == 0.5 and ContactOptions((), 0.0).mu == 0.0
