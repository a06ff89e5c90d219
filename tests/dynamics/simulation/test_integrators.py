"""The integrator step shared by simulate and check, on problems with closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.dynamics.simulation.integrators import INTEGRATORS, step


def _add(q, displacement):
    return q + displacement


def _oscillator(t, q, v):
    """q̈ = −q: q(t) = cos t from (1, 0)."""
    return -q


def _run(integrator, dt, duration=1.0):
    q, v = np.array([1.0]), np.array([0.0])
    steps = round(duration / dt)
    for k in range(steps):
        q, v = step(integrator, _add, _oscillator, k * dt, q, v, dt)
    return q[0], v[0]


@pytest.mark.parametrize("integrator, order", [("rk4", 4), ("semi-implicit", 1), ("euler", 1)])
def test_each_integrator_converges_at_its_order(integrator, order):
    """Halving dt divides the error at t = 1 by 2^order (harmonic oscillator, cos t)."""
    errors = [abs(_run(integrator, dt)[0] - np.cos(1.0)) for dt in (0.01, 0.005)]
    assert errors[0] / errors[1] == pytest.approx(2**order, rel=0.1)


def test_semi_implicit_updates_velocity_first():
    """semi-implicit: q̇⁺ = q̇ + Δt f(q, q̇), then q⁺ = q + Δt q̇⁺ (MuJoCo's Euler)."""
    q, v = step("semi-implicit", _add, _oscillator, 0.0, np.array([1.0]), np.array([0.0]), 0.1)
    assert v[0] == pytest.approx(-0.1) and q[0] == pytest.approx(1.0 - 0.01)


def test_explicit_euler_moves_with_the_old_velocity():
    """euler: q⁺ = q + Δt q̇ with the velocity at the start of the step."""
    q, v = step("euler", _add, _oscillator, 0.0, np.array([1.0]), np.array([0.0]), 0.1)
    assert q[0] == 1.0 and v[0] == pytest.approx(-0.1)


def test_rk4_integrates_a_time_dependent_force_at_the_stage_times():
    """q̈ = t³ from rest: RK4 integrates v = t⁴/4 exactly (Simpson), so the stage times are
    t, t + Δt/2 and t + Δt."""
    def force(t, q, v):
        return np.array([t**3])

    q, v, dt = np.array([0.0]), np.array([0.0]), 0.1
    for k in range(10):
        q, v = step("rk4", _add, force, k * dt, q, v, dt)
    assert v[0] == pytest.approx(0.25, rel=1e-12)


def test_a_given_first_evaluation_is_used():
    """`first` replaces the evaluation at the start of the step (no second call)."""
    calls = []

    def counted(t, q, v):
        calls.append(t)
        return -q

    step("rk4", _add, counted, 0.0, np.array([1.0]), np.array([0.0]), 0.1, np.array([-1.0]))
    assert calls == [0.05, 0.05, 0.1]


def test_unknown_integrators_are_refused():
    """A name that is none of INTEGRATORS raises."""
    assert "rk4" in INTEGRATORS
    with pytest.raises(ValueError, match="unknown integrator"):
        step("leapfrog", _add, _oscillator, 0.0, np.zeros(1), np.zeros(1), 0.1)
