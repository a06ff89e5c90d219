"""render.layout: what the terminal, Markdown and CSV renderings share, from hand-made
results whose words follow by hand: headings with units (revolute's first), rounding
noise as 0 beside large values only, and the footer's facts and inputs with units."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.render.layout import (
    _fact,
    cells,
    footer,
    headings,
    info_lines,
    input_lines,
    matrix_rows,
    mixed_units_note,
)
from robodyn.results import ColumnGroup, Result, column, text_column
from robodyn.values.units import ANGLE, FORCE, LENGTH, MASS, NUMBER, TORQUE


def result(**fields) -> Result:  # type: ignore[no-untyped-def]
    """Gravity torques of a robot whose second joint (slide) is prismatic, listed
    first among the units by its kind: τ = 1e-14 (noise), 0.05 N, 3.5 N·m."""
    values = dict(command="gravity", robot="arm", joints=["slide", "pan", "tilt"],
                  columns=[column("tau", "τ", [0.05, 1e-14, 3.5], [FORCE, TORQUE, TORQUE])])
    return Result(**{**values, **fields})


def test_headings_name_both_units_of_a_mixed_column_revolute_first():
    """'joint', then each title with its unit; a column of N·m and N names both,
    N·m first though a prismatic joint comes first; words and plain numbers no unit."""
    mixed = result(columns=[column("tau", "τ", [1.0, 2.0, 3.0], [FORCE, TORQUE, TORQUE]),
                            column("m", "mass", [1.0, 2.0, 3.0], [MASS] * 3),
                            column("n", "count", [1.0, 2.0, 3.0], [NUMBER] * 3),
                            text_column("type", "type", ["prismatic", "revolute", "revolute"])])
    assert headings(mixed) == ["joint", "τ [N·m | N]", "mass [kg]", "count", "type"]
    group = [column("q", "q", [1.0, 2.0, 3.0], [LENGTH, ANGLE, ANGLE])]
    assert headings(mixed, group) == ["joint", "q [rad | m]"]


def test_the_mixed_units_note_names_the_prismatic_joints_once():
    """Which joints take the second unit, each named once over every column (groups'
    too); none for a table of one unit."""
    group = ColumnGroup("g", "group", [column("q", "q", [1.0, 2.0, 3.0],
                                              [LENGTH, ANGLE, ANGLE])])
    assert mixed_units_note(result(groups=[group])) == [
        "units [revolute | prismatic]: prismatic joints slide"]
    same = result(columns=[column("tau", "τ", [1.0, 2.0, 3.0], [TORQUE] * 3)])
    assert mixed_units_note(same) == []


def test_cells_print_noise_beside_large_values_as_zero():
    """A computed 1e-14 beside 3.5 is rounding noise: 0; six significant digits."""
    assert cells(result()) == [["slide", "0.05"], ["pan", "0"], ["tilt", "3.5"]]


def test_given_values_are_never_noise():
    """A value the description gives (a limit) prints as it is, however small beside
    the others; words as they are; NaN a dash."""
    columns = [column("lower", "lower", [1e-14, 3.5, np.nan], [LENGTH, ANGLE, ANGLE],
                      given=True), text_column("type", "type", ["prismatic", "a", "b"])]
    assert cells(result(columns=columns)) == [["slide", "1e-14", "prismatic"],
                                              ["pan", "3.5", "a"], ["tilt", "—", "b"]]


def test_a_columns_scale_is_its_largest_finite_value():
    """An infinite or NaN value does not make the rest noise."""
    columns = [column("r", "ratio", [1e-3, np.inf, np.nan], [NUMBER] * 3)]
    assert cells(result(columns=columns)) == [["slide", "0.001"], ["pan", "∞"],
                                              ["tilt", "—"]]


def test_matrix_rows_round_noise_against_the_largest_entry():
    """Entries below 1e-12 of the matrix's largest print as 0."""
    matrix = np.array([[2.0, 1e-13], [-1e-13, 0.5]])
    assert matrix_rows(["a", "b"], matrix) == [["a", "2", "0"], ["b", "0", "0.5"]]
    assert matrix_rows(["a"], np.array([[1e-13]])) == [["a", "1e-13"]]


@pytest.mark.parametrize("value, words", [
    (True, "yes"), (False, "no"), (None, "none"), (0.5, "0.5"), ([0.0, 1.5], "0 1.5"),
    ({"a": 1.0, "b": [1.0, 2.0]}, "a 1; b 1 2"), ("text", "text"), (3, "3")])
def test_facts_for_people(value, words):
    """yes/no, none, numbers trimmed, lists space-separated, maps 'key value; …'."""
    assert _fact(value) == words


UNITS = {"q": ["m", "rad", "rad"], "qd": ["m/s", "rad/s", "rad/s"],
         "qdd": ["m/s^2", "rad/s^2", "rad/s^2"]}


def test_input_lines_state_loads_and_versions():
    """The state with its units (revolute's first, pretty), the loads, the versions."""
    inputs = {"q": [0.1, 0.0, 1.5], "qd": [0.0, 0.0, 0.0], "qdd": [0.0, 1.0, 0.0],
              "units": UNITS, "gravity": [0.0, 0.0, -9.81],
              "payload": {"mass": 2.0, "frame": "tool", "com": [0.0, 0.0, 0.05]},
              "rotors": None, "friction": False,
              "versions": {"robodyn": "1.2.3", "pinocchio": "3.0.0"}}
    assert input_lines(inputs) == [
        "state: q = 0.1 0 1.5 [rad | m]; q̇ = 0 0 0 [rad/s | m/s]; q̈ = 0 1 0 "
        "[rad/s² | m/s²]",
        "loads: gravity 0 0 -9.81 m/s²; payload 2 kg at tool (CoM 0 0 0.05 m); rotors "
        "none; friction off",
        "robodyn 1.2.3, pinocchio 3.0.0"]


def test_input_lines_of_a_simulation_a_trajectory_a_wrench_a_base_and_contacts():
    """A simulation starts ('start:') with its settings in units; a trajectory, friction
    from a rotor file, a wrench, a floating base (twist and acceleration only when
    nonzero) and the contacts each have their line."""
    inputs = {"q": [0.0, 0.0, 0.0], "units": UNITS,
              "simulation": {"controller": "pd", "dt": 0.001, "target": [0.1, 0.2, 0.3],
                             "kp": [100.0, 50.0, 50.0],
                             "gain_units": {"kp": ["N/m", "N*m/rad", "N*m/rad"]}},
              "trajectory": "run.csv", "friction": True, "friction_from_rotors": ["pan"],
              "wrench": {"frame": "tool", "reference": "world", "force": [0.0, 0.0, 10.0],
                         "moment": [0.0, 0.0, 0.0]},
              "base": {"frame": "root", "pose": [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                       "twist": [0.0] * 6, "acceleration": [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]},
              "contacts": ["left_foot", "right_foot"]}
    assert input_lines(inputs) == [
        "start: q = 0 0 0 [rad | m]",
        "simulation: controller pd; dt 0.001 s; target 0.1 0.2 0.3 [rad | m]; kp 100 50 50 "
        "[N·m/rad | N/m]",
        "trajectory: run.csv",
        "loads: friction URDF <dynamics> (rotor file for pan)",
        "wrench at tool (world, exerted by the robot): force 0 0 10 N, moment 0 0 0 N·m",
        "floating base root: pose 0 0 1 m, quaternion 0 0 0 1; acceleration 0 0 1 0 0 0",
        "contacts: left_foot, right_foot"]


def test_info_lines_facts_with_units_skipping_what_is_said_elsewhere():
    """Mass and centre of mass with units; other facts by name; the wrench (in the
    inputs), the derivation flags and None values left out."""
    info = {"total_mass": 12.5, "com": [0.0, 0.1, 0.2], "wrench": {"x": 1},
            "derivatives": "central", "limits_exceeded": True, "nothing": None,
            "gravity_direction": "down", "worst_ratio": 0.75}
    assert info_lines(result(info=info)) == [
        "total mass: 12.5 kg", "centre of mass: 0 0.1 0.2 m (world)",
        "gravity direction: down", "worst ratio: 0.75"]


def test_a_floating_bases_wrench_rounds_noise_against_the_weight():
    """The environment's wrench on a 10 kg base under g: a 1e-12 N residue beside the
    98.1 N weight is 0; without a wrench, the base's acceleration."""
    base = {"frame": "root", "wrench": [1e-12, 0.0, 98.1, 0.0, 2.5, 0.0]}
    line = info_lines(result(info={"total_mass": 10.0, "base": base},
                             inputs={"gravity": [0.0, 0.0, -9.81]}))[1]
    assert line == ("base root (world axes, at its origin): the environment must apply force "
                    "0 0 98.1 N, moment 0 2.5 0 N·m")
    moving = info_lines(result(info={"base": {"frame": "root", "wrench": None,
                                              "acceleration": [0, 0, -9.81, 0, 0, 1.0]}}))
    assert moving == ["base root (world axes, at its origin): acceleration 0 0 -9.81 m/s², "
                      "angular 0 0 1 rad/s²"]


def test_a_floating_bases_peaks_over_a_run():
    """Over a run: the peak force and moment, when, and their RMS."""
    base = {"frame": "root", "peak_force": 120.0, "peak_force_time": 0.5, "rms_force": 100.0,
            "peak_moment": 3.0, "peak_moment_time": 1.25, "rms_moment": 1.5}
    assert info_lines(result(info={"base": base})) == [
        "base root (world axes, at its origin): the environment must apply up to 120 N (at "
        "t = 0.5 s; RMS 100 N) and 3 N·m (at t = 1.25 s; RMS 1.5 N·m)"]


def test_contact_lines():
    """A contact's force and moment on the robot, its normal force and friction ratio
    (∞ where it pulls), an unloaded one, its centre of pressure, and over a run the
    normal force's range."""
    contacts = [
        {"frame": "foot", "kind": "6d", "force": [0.0, 1.0, 49.05], "moment": [0.0, 0.5, 0.0],
         "normal_force": 49.05, "friction_ratio": 0.25, "cop": [0.01, 0.0, 0.0]},
        {"frame": "hand", "kind": "3d", "force": [0.0, 0.0, -2.0], "normal_force": -2.0,
         "friction_ratio": None},
        {"frame": "toe", "kind": "3d", "force": [0.0, 0.0, 0.0], "unloaded": True},
        {"frame": "heel", "kind": "3d", "min_normal_force": 10.0, "peak_normal_force": 60.0,
         "peak_friction_ratio": 0.4}]
    assert info_lines(result(info={"contacts": contacts})) == [
        "contact foot (6d): force 0 1 49.05 N (world axes, on the robot), moment 0 0.5 0 N·m; "
        "normal 49.05 N, friction ratio 0.25; centre of pressure 0.01 0 0 m in its frame",
        "contact hand (3d): force 0 0 -2 N (world axes, on the robot); normal -2 N, friction "
        "ratio ∞ (it pulls)",
        "contact toe (3d): force 0 0 0 N (world axes, on the robot); unloaded (no force: no "
        "friction needed)",
        "contact heel (3d): normal force 10 to 60 N, friction ratio up to 0.4"]


def test_torque_ranges_and_contact_motion():
    """Each joint's torque range (unbounded ends ±∞); contact frames still, or which the
    state moves."""
    ranges = {"over": "cones", "joints": {"pan": [-1.5, 2.0], "tilt": [None, None]}}
    still = {"violated": False, "contacts": [{"frame": "foot", "violated": False}]}
    moved = {"violated": True, "contacts": [{"frame": "foot", "violated": True},
                                            {"frame": "hand", "violated": False}]}
    lines = info_lines(result(info={"torque_range": ranges, "contact_motion": still}))
    assert lines == [
        "joint torques over the contact forces inside every friction cone [N·m or N]: "
        "pan -1.5 … 2, tilt −∞ … +∞",
        "contact frames: still (J q̇ = 0, J q̈ + J̇ q̇ = 0)"]
    assert info_lines(result(info={"contact_motion": moved})) == [
        "contact frames moved by the state: foot (the contact is violated)"]


def test_the_footer_is_units_note_facts_notes_then_inputs():
    """In that order."""
    lines = footer(result(info={"total_mass": 2.0}, notes=["a note"],
                          inputs={"trajectory": "run.csv"}))
    assert lines == ["units [revolute | prismatic]: prismatic joints slide",
                     "total mass: 2 kg", "a note", "trajectory: run.csv"]
