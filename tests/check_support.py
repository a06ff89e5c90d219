"""Helpers for the check tests: run check on a file, pick a rule's findings."""

from __future__ import annotations

from pathlib import Path

from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file


def findings(path: str, **options):  # type: ignore[no-untyped-def]
    """The findings of one file with default options (overridden by keyword)."""
    return check_file(path, CheckOptions(**options))


def only(path: str, rule: str, **options):  # type: ignore[no-untyped-def]
    """The findings of one rule."""
    return [f for f in findings(path, **options) if f.rule == rule]


def line_of(path: str, fragment: str) -> int:
    """The line of the first occurrence of `fragment` in a file."""
    for number, line in enumerate(Path(path).read_text().splitlines(), start=1):
        if fragment in line:
            return number
    raise AssertionError(fragment)
