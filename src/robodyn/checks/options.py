"""The settings of a check run: thresholds, sampling, simulation, payload, selection."""

from __future__ import annotations

from dataclasses import dataclass, field

from robodyn.model import STANDARD_GRAVITY, Payload


@dataclass(frozen=True)
class CheckOptions:
    """Everything a check run can be told; defaults are calibrated on real robots.

    Attributes:
        density_range: plausible box-equivalent link density [kg/m³].
        min_mass: links lighter than this [kg] are not judged for density or units.
        triangle_tolerance: relative slack of J1 + J2 ≥ J3 (rounding in the URDF).
        condition_limit: largest acceptable condition number of M(q).
        samples: configurations sampled within the joint limits; seed: their seed.
        integrator: "rk4", "euler" or "semi-implicit"; dt [s]; duration [s].
        drift_limit: largest acceptable relative energy drift of the simulation.
        gravity: [m/s²], world frame.
        payload: a payload to assess, or None.
        lock: joints held fixed in the dynamics checks.
        select, ignore: rule codes to run and to skip (empty select: all).
        per_file_ignores: glob → rule codes skipped for matching files.
    """

    density_range: tuple[float, float] = (10.0, 30000.0)
    min_mass: float = 0.05
    triangle_tolerance: float = 1e-4
    condition_limit: float = 1e10
    samples: int = 16
    seed: int = 0
    integrator: str = "rk4"
    dt: float = 1e-3
    duration: float = 1.0
    drift_limit: float = 1e-4
    gravity: tuple[float, float, float] = STANDARD_GRAVITY
    payload: Payload | None = None
    lock: tuple[str, ...] = ()
    select: frozenset[str] = frozenset()
    ignore: frozenset[str] = frozenset()
    per_file_ignores: dict[str, frozenset[str]] = field(default_factory=dict)
