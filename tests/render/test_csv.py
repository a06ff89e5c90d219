"""render.csv: the text read back with Python's csv module (the comment lines skipped, as
pandas' `comment="#"` does) against closed forms: the pendulum's g(q) = m g l sin q at
full precision, the scara's units per joint, the inputs as columns."""

from __future__ import annotations

import csv
import io
import math

import pytest

from robodyn.calc.loading import load
from robodyn.render.csv import render_csv
from robodyn.results import ColumnGroup, Result, column, text_column
from robodyn.values.units import FORCE, TORQUE


def table(text: str) -> tuple[list[str], list[dict[str, str]]]:
    """The comment lines (without '# ') and the rows, by csv's reader."""
    comments = [line[2:] for line in text.splitlines() if line.startswith("# ")]
    body = "\n".join(line for line in text.splitlines() if not line.startswith("#"))
    return comments, list(csv.DictReader(io.StringIO(body)))


@pytest.fixture(scope="module")
def pendulum() -> Result:
    """The pendulum's gravity torque at q = 0.5 rad: m g l sin q = 1 · 9.81 · 0.5 · sin 0.5."""
    return load("pendulum").gravity(q="0.5")


def test_values_are_full_precision_and_the_closed_form(pendulum):
    """τ reads back as the result's double exactly, and as m g l sin q; the limit and the
    ratio beside it; each with its SI unit."""
    comments, rows = table(render_csv(pendulum))
    [row] = rows
    assert row["joint"] == "pivot"
    assert float(row["tau"]) == pendulum["tau"][0]
    assert float(row["tau"]) == pytest.approx(1.0 * 9.81 * 0.5 * math.sin(0.5), rel=1e-12)
    assert float(row["effort_limit"]) == 10.0
    assert float(row["effort_ratio"]) == pytest.approx(float(row["tau"]) / 10.0, rel=1e-15)
    assert (row["tau_unit"], row["effort_limit_unit"], row["effort_ratio_unit"]) == \
        ("N*m", "N*m", "")
    assert float(row["input_q"]) == 0.5 and row["input_q_unit"] == "rad"
    assert comments[0] == "state: q = 0.5 [rad]"


def test_the_header_is_joint_columns_inputs_then_their_units(pendulum):
    """joint, each column key, input_<state>, then a <key>_unit for each of those."""
    header = render_csv(pendulum).splitlines()[len(table(render_csv(pendulum))[0])]
    keys = ["tau", "effort_limit", "effort_ratio", "input_q"]
    assert header.split(",") == ["joint", *keys, *(f"{k}_unit" for k in keys)]


def test_each_joint_has_its_own_unit():
    """The scara's quill is prismatic: N and m on its row, N·m and rad on the others;
    every state input given is a column."""
    result = load("scara").inverse(q="0 0 0.1 0", qd="1 0 0 0", qdd="0 0 1 0")
    _, rows = table(render_csv(result))
    assert [r["joint"] for r in rows] == ["j1", "j2", "quill", "j4"]
    assert [r["tau_unit"] for r in rows] == ["N*m", "N*m", "N", "N*m"]
    assert [r["input_q_unit"] for r in rows] == ["rad", "rad", "m", "rad"]
    assert [r["input_qdd_unit"] for r in rows] == ["rad/s^2", "rad/s^2", "m/s^2", "rad/s^2"]
    assert [float(r["input_q"]) for r in rows] == [0.0, 0.0, 0.1, 0.0]
    assert [float(r["tau"]) for r in rows] == list(result["tau"])


def test_groups_words_warnings_and_names_that_need_quoting():
    """A nested group's columns are prefixed by its key, another's not; words are cells
    as they are; warnings are comment lines; a name with a comma and a quote reads back
    whole."""
    name = 'a, "b"'
    result = Result("inverse", "arm", [name, "c"], [
        column("tau", "τ", [1.5, -2.0], [TORQUE, FORCE]),
        text_column("type", "type", ["revolute", "prismatic"])],
        groups=[ColumnGroup("fit", "fit", [column("tau", "τ fit", [1.0, 2.0],
                                                  [TORQUE, FORCE])], nested=True),
                ColumnGroup("extra", "extra", [column("rms", "rms", [0.5, 0.25],
                                                      [TORQUE, FORCE])])],
        warnings=["limit exceeded at c"])
    comments, rows = table(render_csv(result))
    assert comments == ["warning: limit exceeded at c"]
    assert list(rows[0]) == ["joint", "tau", "type", "fit_tau", "rms", "tau_unit",
                             "type_unit", "fit_tau_unit", "rms_unit"]
    assert rows[0]["joint"] == name and rows[1]["type"] == "prismatic"
    assert [float(r["fit_tau"]) for r in rows] == [1.0, 2.0]
    assert [r["rms_unit"] for r in rows] == ["N*m", "N"] and rows[0]["type_unit"] == ""
