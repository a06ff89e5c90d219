"""One step of a fixed-step integrator of q̈ = f(t, q, q̇): RK4, semi-implicit or explicit Euler.

The same step serves `simulate` (the user's joint coordinates) and check's energy-drift
rule (Pinocchio's configurations). Positions advance through an `integrate(q, Δ)`
function, so a configuration that is not a vector (a continuous joint's (cos, sin), a
floating base) is advanced on its manifold by `pin.integrate`:

- "rk4": the classical Runge-Kutta scheme on (q, q̇), as MuJoCo's mjINT_RK4;
- "semi-implicit": q̇ first, then q with the new q̇, as MuJoCo's mjINT_EULER (without
  damping): q̇⁺ = q̇ + Δt f(t, q, q̇), q⁺ = q ⊕ Δt q̇⁺;
- "euler": explicit Euler, q⁺ = q ⊕ Δt q̇, q̇⁺ = q̇ + Δt f(t, q, q̇) (it gains energy: for
  teaching and for check's comparison only).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

INTEGRATORS = ("rk4", "semi-implicit", "euler")

#: f(t, q, q̇) → q̈: the accelerations at a state, SI.
Derivative = Callable[[float, Any, np.ndarray], np.ndarray]
#: integrate(q, Δ) → q ⊕ Δ: positions advanced by a displacement Δ = Δt·q̇.
Integrate = Callable[[Any, np.ndarray], Any]


def step(integrator: str, integrate: Integrate, derivative: Derivative, t: float, q: Any,
         v: np.ndarray, dt: float, first: np.ndarray | None = None) -> tuple[Any, np.ndarray]:
    """Advance the state (q, q̇) from t to t + dt.

    Args:
        integrator: "rk4", "semi-implicit" or "euler".
        integrate: advances positions by a displacement (`pin.integrate`, or addition).
        derivative: f(t, q, q̇) → q̈ [rad/s²] or [m/s²].
        t: the time [s] at the start of the step; q, v: the state then.
        dt: the step [s].
        first: f(t, q, v) when the caller has it already (saves an evaluation).

    Returns:
        (q, q̇) at t + dt.
    """
    f = derivative
    a = f(t, q, v) if first is None else first
    if integrator == "euler":
        return integrate(q, dt * v), v + dt * a
    if integrator == "semi-implicit":
        v = v + dt * a
        return integrate(q, dt * v), v
    if integrator != "rk4":
        raise ValueError(f"unknown integrator {integrator!r}")
    half = t + 0.5 * dt
    k1v, k1a = v, a
    q2 = integrate(q, 0.5 * dt * k1v)
    k2v = v + 0.5 * dt * k1a
    k2a = f(half, q2, k2v)
    q3 = integrate(q, 0.5 * dt * k2v)
    k3v = v + 0.5 * dt * k2a
    k3a = f(half, q3, k3v)
    q4 = integrate(q, dt * k3v)
    k4v = v + dt * k3a
    k4a = f(t + dt, q4, k4v)
    velocity = (k1v + 2 * k2v + 2 * k3v + k4v) / 6
    return (integrate(q, dt * velocity),
            v + dt * (k1a + 2 * k2a + 2 * k3a + k4a) / 6)
