"""calc/run_options.py: the record of how a recorded run is read, against its docstring
(defaults, frozen, compared by value, standard library only, apart from calc.options)."""

from __future__ import annotations

import ast
import dataclasses
import inspect
import sys

import pytest

from robodyn.calc import options, run_options
from robodyn.calc.run_options import RunReadingOptions

FIELDS = ("trajectory", "topic", "time_source", "trajectory_units", "smooth")


def test_every_field_defaults_to_unset():
    """Each option is None until given: the readers then apply their own defaults."""
    made = RunReadingOptions()
    assert tuple(f.name for f in dataclasses.fields(made)) == FIELDS
    assert all(getattr(made, name) is None for name in FIELDS)


def test_frozen_and_compared_by_value():
    """The record cannot change once built, and two built alike are equal (and hash
    alike); one differing field makes them differ."""
    given = {"trajectory": "run.csv", "topic": "/joint_states", "smooth": "50 ms"}
    made = RunReadingOptions(**given)
    with pytest.raises(dataclasses.FrozenInstanceError):
        made.topic = "/other"  # type: ignore[misc]
    assert made == RunReadingOptions(**given)
    assert hash(made) == hash(RunReadingOptions(**given))
    assert made != RunReadingOptions(**{**given, "smooth": "off"})


def _imported(module) -> set[str]:  # type: ignore[no-untyped-def]
    """The modules a module imports at its top level."""
    tree = ast.parse(inspect.getsource(module))
    names = {alias.name for node in tree.body if isinstance(node, ast.Import)
             for alias in node.names}
    return names | {str(node.module) for node in tree.body
                    if isinstance(node, ast.ImportFrom)}


def test_standard_library_only_and_apart_from_calc_options():
    """run_options imports only the standard library, and calc.options (what every
    one-off calculation loads) does not import it."""
    roots = {name.split(".")[0] for name in _imported(run_options)}
    assert roots <= set(sys.stdlib_module_names) | {"__future__"}
    assert "robodyn.calc.run_options" not in _imported(options)
    assert "run_options" not in inspect.getsource(options).split('"""', 2)[2]
