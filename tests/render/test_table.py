"""render.table: the terminal tables of a calculation against closed forms (the two-link
arm's gravity torques and mass matrix, point masses at the link tips), the boxes in
their order, and the width they may take."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robodyn.calc.loading import load
from robodyn.render import table as table_module
from robodyn.render.boxes import width
from robodyn.render.table import render_table
from robodyn.results import ColumnGroup, Result, column, format_number
from robodyn.values.units import TORQUE

Q1, Q2 = 0.3, 0.2
M1, M2, L1, L2, G = 1.0, 0.5, 1.0, 0.8, 9.81
I1, I2 = 0.4 * M1 * 0.05**2, 0.4 * M2 * 0.05**2  # the spheres' own inertia


@pytest.fixture(scope="module")
def arm() -> Result:
    """τ at rest at q = (0.3, 0.2) with M(q) and C(q, q̇)."""
    return load("two_link_arm").inverse(q=f"{Q1} {Q2}", matrices=True)


def cell_values(text: str, name: str) -> list[str]:
    """The cells of the first row of `name` in a box table."""
    line = next(line for line in text.splitlines() if line.startswith(f"│ {name} "))
    return [cell.strip() for cell in line.strip("│").split("│")][1:]


def test_gravity_torques_and_mass_matrix_are_the_closed_forms(arm):
    """τ = g(q) of point masses; M(q) with m2 l1 l2 cos q2 coupling; each printed to six
    digits, in that order, then the inputs."""
    text = render_table(arm, fit=False)
    tau1 = (M1 + M2) * G * L1 * math.cos(Q1) + M2 * G * L2 * math.cos(Q1 + Q2)
    tau2 = M2 * G * L2 * math.cos(Q1 + Q2)
    m11 = (M1 + M2) * L1**2 + M2 * L2**2 + 2 * M2 * L1 * L2 * math.cos(Q2) + I1 + I2
    m12 = M2 * L2**2 + M2 * L1 * L2 * math.cos(Q2) + I2
    m22 = M2 * L2**2 + I2
    lines = text.splitlines()
    assert lines[0] == "robodyn inverse: two_link_arm"
    assert "┃ joint    ┃ τ [N·m] ┃" in lines
    boxes = text.split("M(q) [SI]\n")
    assert cell_values(boxes[0], "shoulder") == [format_number(tau1)]
    assert cell_values(boxes[0], "elbow") == [format_number(tau2)]
    assert cell_values(boxes[1], "shoulder") == [format_number(m11), format_number(m12)]
    assert cell_values(boxes[1], "elbow") == [format_number(m12), format_number(m22)]
    assert text.index("M(q) [SI]") < text.index("C(q, q̇) [SI]") < text.index("state: q =")
    assert lines[-1].startswith("robodyn ") and text.endswith("\n")


def test_a_width_wraps_the_footer_and_fits_the_boxes(arm):
    """No line wider than the width asked; the footer's words all kept."""
    wide = render_table(arm, fit=False)
    narrow = render_table(arm, width=40)
    assert max(width(line) for line in wide.splitlines()) > 40
    assert max(width(line) for line in narrow.splitlines()) <= 40
    assert narrow.split() == wide.split()  # the same words, wrapped


def test_fit_takes_the_terminals_width_and_a_file_any(arm, monkeypatch):
    """fit (the default): the terminal's width; fit False: no limit, the terminal not
    even asked."""
    monkeypatch.setattr(table_module, "terminal_width", lambda: 40)
    assert max(width(line) for line in render_table(arm).splitlines()) <= 40

    def refused() -> int:
        raise AssertionError("a file's table asked the terminal's width")

    monkeypatch.setattr(table_module, "terminal_width", refused)
    assert render_table(arm, fit=False) == render_table(arm, width=None, fit=False)


def test_a_group_has_its_own_box_after_the_main_one():
    """A group's columns in a box titled by the group, after the main table."""
    result = Result("inverse", "arm", ["a", "b"], [column("tau", "τ", [1.0, 2.0],
                                                          [TORQUE] * 2)],
                    groups=[ColumnGroup("fit", "measured against the model",
                                        [column("rms", "rms", [0.5, 0.25], [TORQUE] * 2)])])
    text = render_table(result, fit=False)
    assert text.index("robodyn inverse: arm") < text.index("measured against the model")
    after = text.split("measured against the model\n")[1]
    assert "rms [N·m]" in after and cell_values(after, "b") == ["0.25"]


def test_a_matrix_box_names_the_joints_it_has():
    """A matrix of fewer rows than joints (a floating base's actuated part) names its
    own joints only."""
    result = Result("inverse", "arm", ["a", "b", "c"],
                    [column("tau", "τ", [1.0, 2.0, 3.0], [TORQUE] * 3)],
                    matrices={"m": ("M", np.array([[1.0, 0.0], [0.0, 2.0]]))})
    box = render_table(result, fit=False).split("M\n")[1]
    assert cell_values(box, "a") == ["1", "0"] and cell_values(box, "b") == ["0", "2"]
    assert "│ c " not in box
