"""check's and report's settings record (calc/check_settings.py): frozen, every field
"not given" by default (so [tool.robodyn] fills it), and built from the standard library
alone, as its docstring promises."""

from __future__ import annotations

import ast
import dataclasses
import sys
from pathlib import Path

import pytest

from robodyn.calc import check_settings as S
from robodyn.calc.check_settings import CheckSettings


def test_settings_are_frozen_and_compared_by_value():
    """Two records of the same values are equal and hash alike; none can be changed."""
    one = CheckSettings(select=("I",), samples=4, no_config=True)
    assert one == CheckSettings(select=("I",), samples=4, no_config=True)
    assert hash(one) == hash(CheckSettings(select=("I",), samples=4, no_config=True))
    assert one != CheckSettings(select=("I",), samples=5, no_config=True)
    with pytest.raises(dataclasses.FrozenInstanceError):
        one.samples = 8  # type: ignore[misc]


def test_every_default_means_not_given():
    """Each field defaults to None, an empty tuple or False: what the command line has
    when the option is absent, so the configured value (or check's own) is taken."""
    defaults = {f.name: f.default for f in dataclasses.fields(CheckSettings)}
    assert set(defaults) == {"select", "ignore", "samples", "seed", "integrator", "dt",
                             "duration", "lock", "config_path", "no_config", "fail_on",
                             "jobs"}
    for name, default in defaults.items():
        assert default is None or default == () or default is False, name


def test_the_module_imports_the_standard_library_only():
    """Its imports are __future__ and standard-library modules (no numpy, no robodyn
    module that would load them: a one-off calculation never pays for it)."""
    tree = ast.parse(Path(S.__file__).read_text(encoding="utf-8"))
    imported = {node.module.split(".")[0] for node in ast.walk(tree)
                if isinstance(node, ast.ImportFrom) and node.module}
    imported |= {alias.name.split(".")[0] for node in ast.walk(tree)
                 if isinstance(node, ast.Import) for alias in node.names}
    assert imported, "the module imports something (dataclasses)"
    assert imported <= set(sys.stdlib_module_names) | {"__future__"}, imported
