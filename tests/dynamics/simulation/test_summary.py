"""The summary of a simulated run (`summarise`, `settling_times`, `energy_drift`) on runs
made by hand, so every count, time and ratio is known: errors and settling, torques
against limits, saturation, limit crossings, static friction's hold and energy drift."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from robodyn.dynamics.simulation.loop import Limits, Run
from robodyn.dynamics.simulation.summary import (
    ENERGY_DRIFT_LIMIT,
    STUCK_SHARE,
    energy_drift,
    settling_times,
    summarise,
)

ROWS = 101  # t = 0, 0.01, …, 1 s


def _run(**changes) -> Run:  # type: ignore[no-untyped-def]
    """Two joints (a revolute 'swing', a prismatic 'slide'), at rest at 0.1 with τ = 1,
    limits 5 N·m / 50 N, 2 rad/s / 1 m/s, ±1 rad / [0, 0.5] m; no aim, energy 0."""
    t = np.linspace(0.0, 1.0, ROWS)
    zeros = np.zeros((ROWS, 2))
    run = Run(["swing", "slide"], [False, True], "none", "rk4", 0.01, False, t,
              np.full((ROWS, 2), 0.1), zeros, zeros, np.ones((ROWS, 2)), None,
              np.zeros((ROWS, 2), dtype=bool), np.zeros((ROWS, 2), dtype=bool),
              np.zeros(ROWS), np.zeros(ROWS),
              Limits(np.array([5.0, 50.0]), np.array([2.0, 1.0]), np.array([-1.0, 0.0]),
                     np.array([1.0, 0.5])))
    return replace(run, **changes)


def test_settling_is_timed_from_the_first_row_within_the_given_band():
    """Times starting at 10 s: within 2 % from the fourth row (3 s after the start) and
    from the second (1 s); with a 50 % band, from the third and the second; with a band
    of 100 %, an error that never grows is settled from the start."""
    t = 10.0 + np.arange(5.0)
    error = np.array([[1.0, 2.0], [0.6, 0.01], [0.3, 0.02], [0.01, -0.02], [0.0, 0.0]])
    assert settling_times(t, error) == pytest.approx([3.0, 1.0])
    assert settling_times(t, error, band=0.5) == pytest.approx([2.0, 1.0])
    assert settling_times(t, error, band=1.0) == pytest.approx([0.0, 0.0])


def test_energy_drift_is_relative_to_the_largest_kinetic_energy():
    """E = K + V drifting by 0.003 J with a peak K of 2 J: 0.0015; a run that never
    moves: 0."""
    t = np.linspace(0.0, 1.0, ROWS)
    kinetic = 2.0 * np.sin(np.pi * t)**2
    potential = 5.0 - kinetic + 0.003 * t
    assert energy_drift(_run(kinetic=kinetic, potential=potential)) == pytest.approx(0.0015)
    assert energy_drift(_run(potential=np.full(ROWS, 4.0))) == 0.0


def test_without_an_aim_the_final_positions_are_shown():
    """No aim: q(T) per joint, the peak torque and its ratio to the limit, no warnings."""
    result = summarise(_run())
    assert result.keys() == ["q_final", "peak_tau", "effort_limit", "peak_effort_ratio"]
    assert result["q_final"] == pytest.approx([0.1, 0.1])
    assert result["peak_effort_ratio"] == pytest.approx([1 / 5, 1 / 50])
    assert result.warnings == [] and result.info["limits_exceeded"] is False
    assert result.info["samples"] == ROWS and result.info["duration"] == 1.0
    assert result.units["q_final"] == ["rad", "m"]


def test_with_an_aim_the_errors_settling_and_loop_are_shown():
    """q → 0.1 as e(t) = 0.9 e^{−5t} from q* = 1: final and largest |e|, the 2 % settling
    time (the first row after e < 0.018, t > ln 50 / 5), and ω_n, ζ as given."""
    t = np.linspace(0.0, 1.0, ROWS)
    error = 0.9 * np.exp(-5 * t)
    q = np.column_stack([1.0 - error, np.full(ROWS, 0.1)])
    run = _run(q=q, desired=np.column_stack([np.ones(ROWS), np.full(ROWS, 0.1)]))
    result = summarise(run, linear=(np.array([3.0, 4.0]), np.array([0.5, 0.7])))
    assert result["final_error"] == pytest.approx([error[-1], 0.0])
    assert result["max_error"] == pytest.approx([0.9, 0.0])
    settle = t[np.flatnonzero(t > np.log(50) / 5)[0]]
    assert result["settling_time"][0] == pytest.approx(settle)
    assert np.isnan(result["settling_time"][1])  # e(0) = 0
    assert list(result["natural_frequency"]) == [3.0, 4.0]
    assert list(result["damping_ratio"]) == [0.5, 0.7]


def test_torque_over_the_effort_limit_is_warned_of_and_saturation_noted():
    """|τ| above 5 N·m in rows 40…59 (first at 0.4 s): a warning with the count; τ at the
    limit itself (5 + rounding) is not over it; with saturation, a note of the clipped
    rows and a column counting them."""
    tau = np.ones((ROWS, 2))
    tau[40:60, 0] = -7.0
    tau[70, 0] = 5.0 * (1 + 1e-13)
    saturated = np.zeros((ROWS, 2), dtype=bool)
    saturated[[10, 12], 1] = True
    result = summarise(_run(tau=tau, saturate=True, saturated=saturated))
    assert result.warnings == ["joint 'swing': |τ| exceeds its effort limit 5 N·m in 20 of "
                               "101 rows (first at t = 0.4 s); --saturate would clip it"]
    assert result.notes == ["joint 'slide': τ saturated at ±50 N in 2 of 101 rows (first at "
                            "t = 0.1 s)"]
    assert list(result["saturated"]) == [0.0, 2.0]
    assert result.info["limits_exceeded"] is True


def test_speed_over_its_limit_and_a_crossed_position_limit_are_warned_of():
    """The slide at 1.5 m/s in 3 rows and below 0 m from row 90: a velocity warning with
    its peak, and a lower-limit crossing at t = 0.9 s counting the rows outside."""
    qd = np.zeros((ROWS, 2))
    qd[[5, 6, 7], 1] = [1.2, 1.5, 1.1]
    q = np.full((ROWS, 2), 0.1)
    q[90:, 1] = -0.01
    result = summarise(_run(qd=qd, q=q))
    assert result.warnings == [
        "joint 'slide': |q̇| exceeds its velocity limit 1 m/s in 3 of 101 rows (peak 1.5)",
        "joint 'slide' crosses its lower limit 0 m at t = 0.9 s (outside in 11 of 101 rows); "
        "the simulation does not stop at limits"]


def test_an_energy_drift_beyond_checks_limit_is_warned_of_when_conservative():
    """Drift 1e-3 of the peak kinetic energy: measured and warned of when nothing but
    gravity works; not measured otherwise. Energies at rounding level are shown as 0."""
    t = np.linspace(0.0, 1.0, ROWS)
    kinetic = np.sin(np.pi * t)**2
    potential = 1e3 - kinetic + 1e-3 * t
    run = _run(kinetic=kinetic, potential=potential)
    result = summarise(run, conservative=True)
    assert result.info["energy_drift"] == pytest.approx(1e-3)
    assert ENERGY_DRIFT_LIMIT < 1e-3
    assert result.warnings[0].startswith("the energy drifts 0.001 relative to the largest "
                                         "kinetic energy, more than check's limit 0.0001")
    assert "energy_drift" not in summarise(run).info
    tiny = summarise(_run(kinetic=np.zeros(ROWS), potential=np.r_[1e-15, np.full(ROWS - 1, 1e3)]))
    assert tiny.info["energy_start"] == 0.0 and tiny.info["energy_end"] == 1e3


def test_static_friction_holding_a_joint_while_its_aim_moves_is_warned_of():
    """The aim of 'swing' moves every row while it is held at rest in 10 of 101 rows (more
    than 5 %): a warning from the first such row; 5 held rows are not warned of."""
    t = np.linspace(0.0, 1.0, ROWS)
    desired = np.column_stack([0.1 + t, np.full(ROWS, 0.1)])
    stuck = np.zeros((ROWS, 2), dtype=bool)
    stuck[20:30, 0] = True
    result = summarise(_run(desired=desired, stuck=stuck))
    assert 10 > STUCK_SHARE * ROWS > 5
    assert len(result.warnings) == 1 and result.warnings[0].startswith(
        "joint 'swing': static friction held it at rest in 10 of 101 rows while its "
        "reference moved (first at t = 0.2 s; max |e| 1 rad)")
    stuck[25:30, 0] = False
    assert summarise(_run(desired=desired, stuck=stuck)).warnings == []


def test_a_joint_held_short_of_a_fixed_target_is_a_note():
    """A fixed target 0.03 m beyond where the slide ends held: a note, no warning; held
    at its target exactly: nothing."""
    desired = np.column_stack([np.full(ROWS, 0.1), np.full(ROWS, 0.13)])
    stuck = np.zeros((ROWS, 2), dtype=bool)
    stuck[50:, 1] = True
    result = summarise(_run(desired=desired, stuck=stuck))
    assert result.warnings == []
    assert result.notes == ["joint 'slide' ends held by static friction 0.03 m from its "
                            "target"]
    on_target = desired.copy()
    on_target[:, 1] = 0.1
    assert summarise(_run(desired=on_target, stuck=stuck)).notes == []
