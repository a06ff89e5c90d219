"""calc/options.py: the option records' own logic (a payload's details without its mass,
contacts given a shared ground normal, μ's default) and the promises of its docstring
(frozen records, value or identity comparison, only the standard library imported)."""

from __future__ import annotations

import ast
import dataclasses
import inspect
import sys

import pytest

from robodyn.calc import options as O
from robodyn.errors import InputError


@pytest.mark.parametrize(("given", "expected"), [
    ({}, False),
    ({"payload": "2 kg"}, False),
    ({"payload": "2 kg", "payload_frame": "tool0", "payload_com": "0 0 0.1"}, False),
    ({"payload_frame": "tool0"}, True),
    ({"payload_com": "0 0 0.1"}, True),
    ({"payload_inertia": "0.01 0.01 0.01"}, True),
])
def test_payload_details_without_mass(given, expected):
    """A frame, CoM or inertia of a payload is flagged only when its mass is missing."""
    assert O.LoadOptions(**given).payload_details_without_mass() is expected


def test_contacts_take_the_shared_normal_unless_they_name_their_own():
    """--contact-normal "0, 0 1" is appended as @0,0,1 (commas and spaces alike) to each
    contact that names no normal; a contact's own @… is kept as written."""
    made = O.ContactOptions.of(["FL_foot", "FR_foot@0,1,0", "trunk:6d"], "0, 0 1", 0.8)
    assert made.contacts == ("FL_foot@0,0,1", "FR_foot@0,1,0", "trunk:6d@0,0,1")
    assert made.friction_coefficient == 0.8


def test_contacts_normal_frame_keyword():
    """The normal "frame" (the contact frame's own z) is appended as @frame."""
    assert O.ContactOptions.of(["foot"], "frame").contacts == ("foot@frame",)


def test_contacts_without_a_normal_are_as_given():
    """No --contact-normal: the contacts as given, as a tuple; None gives none."""
    assert O.ContactOptions.of(["a", "b:point"], None).contacts == ("a", "b:point")
    assert O.ContactOptions.of(None, None) == O.ContactOptions()


@pytest.mark.parametrize("normal", ["0 0", "0 0 0", "up"])
def test_a_bad_shared_normal_is_named_as_its_option(normal):
    """A normal that is not 3 numbers with a length is refused, naming --contact-normal
    and the text, even before any contact uses it."""
    with pytest.raises(InputError, match=f"--contact-normal: the normal '{normal}'"):
        O.ContactOptions.of([], normal)


@pytest.mark.parametrize(("given", "mu"), [(None, 0.5), (0.9, 0.9), (0.0, 0.0)])
def test_mu_defaults_to_the_friction_coefficient(given, mu):
    """μ is the given coefficient, 0 included (frictionless, not "unset"), else 0.5."""
    assert O.ContactOptions(friction_coefficient=given).mu == mu
    assert O.FRICTION_COEFFICIENT == 0.5


@pytest.mark.parametrize("record", [O.SourceOptions, O.LoadOptions, O.StateOptions,
                                    O.WrenchOptions, O.BaseOptions, O.ContactOptions,
                                    O.StanceOptions, O.OutputOptions])
def test_records_are_frozen(record):
    """Every record is immutable once the CLI built it."""
    made = record()
    name = dataclasses.fields(made)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(made, name, getattr(made, name))


def test_value_records_compare_by_value_the_others_by_identity():
    """State, load, contacts and output compare (and hash) by value; sources, wrench,
    base and stance by identity, as the module's docstring says."""
    for record, value in ((O.LoadOptions, {"payload": "1 kg"}), (O.StateOptions, {"q": "0"}),
                          (O.ContactOptions, {"contacts": ("a",)}),
                          (O.OutputOptions, {"fmt": "json"})):
        assert record(**value) == record(**value)
        assert hash(record(**value)) == hash(record(**value))
        assert record(**value) != record()
    for record in (O.SourceOptions, O.WrenchOptions, O.BaseOptions, O.StanceOptions):
        made = record()
        assert made == made and made != record()


def test_defaults():
    """The documented defaults: wrench axes local-world-aligned (one of the references),
    friction on, empty source maps that no two records share."""
    assert O.WrenchOptions().reference == "local-world-aligned" in O.WRENCH_REFERENCES
    assert O.LoadOptions().friction is True
    first, second = O.SourceOptions(), O.SourceOptions()
    assert first.xacro_args == {} and first.package_paths == {}
    assert first.xacro_args is not second.xacro_args


def test_only_the_standard_library_is_imported_at_the_top():
    """The module imports nothing but the standard library where it is loaded (the CLI
    builds the records before numpy): robodyn modules only inside functions."""
    tree = ast.parse(inspect.getsource(O))
    top = [node for node in tree.body if isinstance(node, ast.Import | ast.ImportFrom)]
    modules = {alias.name for node in top if isinstance(node, ast.Import)
               for alias in node.names}
    modules |= {node.module for node in top if isinstance(node, ast.ImportFrom)}
    roots = {str(name).split(".")[0] for name in modules}
    assert roots and roots <= set(sys.stdlib_module_names) | {"__future__"}
