"""One step of a fixed-step integrator of q̈ = f(t, q, q̇): RK4, semi-implicit or explicit Euler.

The same step serves `simulate` (the user's joint coordinates) and check's energy-drift
rule (Pinocchio's configurations). Positions advance through an `integrate(q, Δ)`
function, so a configuration that is not a vector (a continuous joint's (cos, sin), a
floating base) is advanced on its manifold by `pin.integrate`:

- "rk4": the classical Runge-Kutta scheme on (q, q̇), as MuJoCo's mjINT_RK4. On a
  configuration space that is not flat (a floating base's SO(3)) it runs in the chart at
  the step's start: the state is (δ, q̇) with q = q0 ⊕ δ, whose rate is
  δ̇ = (∂(q0 ⊕ δ)/∂δ)⁻¹ q̇ (the inverse right Jacobian of the exponential, `chart`), so
  every stage's velocity is expressed in the same tangent space and the step is fourth
  order (error ×1/16 per halved step); on a flat space δ̇ = q̇ and this is the textbook
  scheme;
- "semi-implicit": q̇ first, then q with the new q̇, as MuJoCo's mjINT_EULER (without
  damping): q̇⁺ = q̇ + Δt f(t, q, q̇), q⁺ = q ⊕ Δt q̇⁺;
- "euler": explicit Euler, q⁺ = q ⊕ Δt q̇, q̇⁺ = q̇ + Δt f(t, q, q̇) (it gains energy: for
  teaching and for check's comparison only).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

INTEGRATORS = ("rk4", "semi-implicit", "euler")

#: f(t, q, q̇) → q̈: the accelerations at a state, SI.
Derivative = Callable[[float, np.ndarray, np.ndarray], np.ndarray]
#: integrate(q, Δ) → q ⊕ Δ: positions advanced by a displacement Δ = Δt·q̇.
Integrate = Callable[[np.ndarray, np.ndarray], np.ndarray]
#: chart(q0, δ, q̇) → δ̇: the rate of a displacement δ from q0 (q = q0 ⊕ δ) moving at q̇.
Chart = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def step(integrator: str, integrate: Integrate, derivative: Derivative, t: float, q: np.ndarray,
         v: np.ndarray, dt: float, first: np.ndarray | None = None,
         chart: Chart | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Advance the state (q, q̇) from t to t + dt.

    Args:
        integrator: "rk4", "semi-implicit" or "euler".
        integrate: advances positions by a displacement (`pin.integrate`, or addition).
        derivative: f(t, q, q̇) → q̈ [rad/s²] or [m/s²].
        t: the time [s] at the start of the step; q, v: the state then.
        dt: the step [s].
        first: f(t, q, v) when the caller has it already (saves an evaluation).
        chart: for RK4 on a curved configuration space, δ̇ of a displacement from q (see
            the module); None: a flat one (δ̇ = q̇).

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
    rate = chart if chart is not None else _flat
    half = t + 0.5 * dt
    k1v, k1a = v, a
    d2 = 0.5 * dt * k1v
    k2v = v + 0.5 * dt * k1a
    k2a = f(half, integrate(q, d2), k2v)
    k2d = rate(q, d2, k2v)
    d3 = 0.5 * dt * k2d
    k3v = v + 0.5 * dt * k2a
    k3a = f(half, integrate(q, d3), k3v)
    k3d = rate(q, d3, k3v)
    d4 = dt * k3d
    k4v = v + dt * k3a
    k4a = f(t + dt, integrate(q, d4), k4v)
    k4d = rate(q, d4, k4v)
    velocity = (k1v + 2 * k2d + 2 * k3d + k4d) / 6
    return (integrate(q, dt * velocity),
            v + dt * (k1a + 2 * k2a + 2 * k3a + k4a) / 6)


def _flat(q: np.ndarray, displacement: np.ndarray, v: np.ndarray) -> np.ndarray:
    """δ̇ = q̇ on a flat configuration space."""
    return v
