"""robodyn.results: how a number is shown to people, and columns from any sequence."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robodyn.results import column, format_number, text_column
from robodyn.values.units import NUMBER


@pytest.mark.parametrize(("value", "scale", "shown"), [
    (1.23456789, 0.0, "1.23457"), (-0.0, 0.0, "0"), (None, 0.0, "—"),
    (math.nan, 0.0, "—"), (math.inf, 0.0, "∞"), (-math.inf, 0.0, "-∞"),
    (1e-14, 10.0, "0"), (1e-14, 0.0, "1e-14"), (1e-320, 0.0, "1e-320"),
    (123456789.0, 0.0, "1.23457e+08"), (-2.5e-7, 1e-3, "-2.5e-07")])
def test_numbers_for_people(value, scale, shown):
    """Six significant digits; a dash for none, ∞ for an infinite one, 0 for rounding
    noise below 1e-12 of the scale beside it, a subnormal as repr gives it."""
    assert format_number(value, scale) == shown


def test_columns_from_any_sequence():
    values = column("tau", "τ [N·m]", [1, 2], (NUMBER, NUMBER))
    assert values.values.dtype == float and list(values.values) == [1.0, 2.0]
    words = text_column("type", "type", ["revolute", "prismatic"])
    assert np.isnan(words.values).all() and words.text == ("revolute", "prismatic")
    assert values.uniform_kind is NUMBER and values.text is None
