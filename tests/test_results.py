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


def test_a_result_answers_in_and_iterates_its_keys():
    """`"tau" in result` and `list(result)` go by its keys (columns, groups' and matrices),
    as for a mapping: Python's fallback to result[0], result[1], … raised a KeyError
    naming 0."""
    from robodyn.results import ColumnGroup, Result

    tau = column("tau", "τ [N·m]", [1, 2], (NUMBER, NUMBER))
    rms = column("residual_rms", "rms", [0.1, 0.2], (NUMBER, NUMBER))
    result = Result("inverse", "arm", ["a", "b"], [tau],
                    groups=[ColumnGroup("comparison", "measured", [rms])],
                    matrices={"mass_matrix": ("M", np.eye(2))})
    assert "tau" in result and "residual_rms" in result and "mass_matrix" in result
    assert "qdd" not in result and 0 not in result
    assert list(result) == ["tau", "residual_rms", "mass_matrix"] == result.keys()
