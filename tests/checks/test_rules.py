"""The rule table's invariants (codes, families, names) and `expand`'s selectors against
sets worked out from the table by hand: case, whitespace, unions, empty selectors."""

from __future__ import annotations

import re

import pytest

from robodyn.checks.rules import FAMILIES, RULES, expand
from robodyn.findings import Severity

LETTERS = {"S": "structure", "I": "inertia", "U": "units", "G": "geometry", "D": "dynamics",
           "P": "payload"}


def test_every_code_names_its_rule_and_its_family():
    """Each key is its rule's code, a family letter and three digits; the letter is the
    family's, and the families are exactly FAMILIES."""
    for code, rule in RULES.items():
        assert rule.code == code and re.fullmatch(r"[SIUGDP]\d{3}", code)
        assert rule.family == LETTERS[code[0]]
    assert set(FAMILIES) == {rule.family for rule in RULES.values()} == set(LETTERS.values())


def test_names_are_unique_kebab_case_and_summaries_one_line():
    """No two rules share a name; names are lower-case kebab-case; summaries one line."""
    names = [rule.name for rule in RULES.values()]
    assert len(set(names)) == len(names)
    assert all(re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)*", name) for name in names)
    assert all(rule.summary and "\n" not in rule.summary for rule in RULES.values())
    assert all(isinstance(rule.severity, Severity) for rule in RULES.values())


def test_codes_are_numbered_without_gaps_per_family():
    """Within a family the codes run 001, 002, … with none missing (a retired code would
    need saying so)."""
    for letter in LETTERS:
        numbers = sorted(int(code[1:]) for code in RULES if code[0] == letter)
        assert numbers == list(range(1, len(numbers) + 1)), letter


@pytest.mark.parametrize("selector, expected", [
    ("i003", {"I003"}),
    ("  D00  ", {f"D00{i}" for i in range(1, 10)}),
    ("D01", {"D010", "D011", "D012", "D013"}),
    ("GEOMETRY", {f"G00{i}" for i in range(1, 8)}),
    ("Mesh-Scale", {"G004"}),
])
def test_selectors_ignore_case_and_surrounding_space(selector, expected):
    """Codes, prefixes, families and names match whatever their case, spaces stripped."""
    assert expand([selector]) == expected


def test_selectors_add_up():
    """Several selectors select the union of what each names; overlaps count once."""
    assert expand(["payload", "P001", "S01"]) == {"P001", "P002", "P003", "S010", "S011",
                                                  "S012", "S013", "S014", "S015", "S016",
                                                  "S017"}
    assert expand([]) == set()
    assert expand(list(LETTERS)) == set(RULES)


@pytest.mark.parametrize("selector", ["", "   ", "X", "I0031", "inertias", "D014"])
def test_a_selector_naming_no_rule_is_refused_as_given(selector):
    """An empty selector (which prefixes every code) and one that matches nothing raise
    ValueError carrying the selector exactly as written."""
    with pytest.raises(ValueError) as caught:
        expand(["I001", selector])
    assert caught.value.args == (selector,)
