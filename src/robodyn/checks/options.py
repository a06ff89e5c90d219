"""The settings of a check run: thresholds, sampling, simulation, payload, selection."""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field

from robodyn.description.packages import Sources
from robodyn.errors import InputError
from robodyn.model import STANDARD_GRAVITY, Payload

INTEGRATORS = ("rk4", "euler", "semi-implicit")
MAX_STEPS = 1_000_000  # of the energy-drift simulation: ~20 s of ABA calls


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
        jobs: files checked at once (processes).
        collect: also gather what a report shows beyond the rules' own numbers (the
            model's tables, the holding-torque envelopes); off for plain checks.
        base: "fixed" or "floating" (the whole body's mass matrix, base included, is
            judged, and nothing is welded to the world).
        contacts: frames the robot stands on ("FRAME[:point|:6d]"): the stance's static
            balance is judged (D013); friction_coefficient: μ for it.
        srdf, stance: the SRDF and its <group_state> giving the stance (default: every
            joint at 0, the base at the origin).
        sources: xacro arguments and package folders of the files.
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
    jobs: int = 1
    collect: bool = False
    base: str = "fixed"
    contacts: tuple[str, ...] = ()
    friction_coefficient: float = 0.5
    srdf: str | None = None
    stance: str | None = None
    sources: Sources = field(default_factory=Sources.of)

    def __post_init__(self) -> None:
        """Refuse settings out of bounds, wherever they came from (options or config)."""
        self._refuse_wrong_types()
        low, high = self.density_range
        bounds = [
            ("samples", self.samples, 1 <= self.samples <= 100_000, "from 1 to 100000"),
            ("seed", self.seed, 0 <= self.seed < 2**32, "from 0 to 2^32 − 1"),
            ("integrator", self.integrator, self.integrator in INTEGRATORS,
             f"one of {', '.join(INTEGRATORS)}"),
            ("dt", self.dt, 1e-7 <= self.dt <= 1.0, "from 1e-7 to 1 s"),
            ("duration", self.duration, 0.0 <= self.duration <= 3600.0, "from 0 to 3600 s"),
            ("drift-limit", self.drift_limit, 0.0 < self.drift_limit < 1e6, "a positive number"),
            ("condition-limit", self.condition_limit, 1.0 < self.condition_limit < 1e300,
             "above 1"),
            ("triangle-tolerance", self.triangle_tolerance,
             0.0 <= self.triangle_tolerance < 1.0, "from 0 to 1"),
            ("density-min", low, 0.0 < low < high < 1e9, "positive and below density-max"),
            ("min-mass", self.min_mass, 0.0 <= self.min_mass < 1e6, "a mass ≥ 0 [kg]"),
            ("jobs", self.jobs, 1 <= self.jobs <= 64, "from 1 to 64"),
            ("base", self.base, self.base in ("fixed", "floating"), "fixed or floating"),
            ("friction-coefficient", self.friction_coefficient,
             0.0 <= self.friction_coefficient < 1e3, "a number ≥ 0"),
        ]
        for name, value, ok, expected in bounds:
            if not ok:
                raise InputError(f"check setting {name} = {value!r}: expected {expected}")
        if self.duration / self.dt > MAX_STEPS:
            raise InputError(f"check settings duration {self.duration:g} s and dt {self.dt:g} s "
                             f"ask for {self.duration / self.dt:.3g} steps; at most "
                             f"{MAX_STEPS} are simulated", "use a larger dt or a shorter duration")
        if self.contacts and self.base != "floating":
            raise InputError("check --contact needs --base floating (a fixed base stands on "
                             "the world)", "add --base floating")
        if (self.srdf or self.stance) and self.base != "floating":
            raise InputError(f"check --{'srdf' if self.srdf else 'stance'} needs --base "
                             "floating (it gives the stance of a robot on its feet)",
                             "add --base floating")
        if self.payload is not None and not 0.0 <= self.payload.mass <= 1e6:
            raise InputError(f"--payload: mass {self.payload.mass:g} kg must be from 0 to 1e6")

    def _refuse_wrong_types(self) -> None:
        """A setting of the wrong type (the API's samples="16"), named before the bounds
        compare it (a bare TypeError from `<=` otherwise)."""
        whole = ("samples", "seed", "jobs")
        real = ("min_mass", "triangle_tolerance", "condition_limit", "dt", "duration",
                "drift_limit", "friction_coefficient")
        for name in whole + real:
            value = getattr(self, name)
            kind = numbers.Integral if name in whole else numbers.Real
            if isinstance(value, bool) or not isinstance(value, kind):
                expected = "a whole number" if name in whole else "a number (SI units)"
                raise InputError(f"check setting {name.replace('_', '-')} = {value!r}: "
                                 f"expected {expected}")
        density = self.density_range
        if (not isinstance(density, tuple | list) or len(density) != 2
                or not all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                           for v in density)):
            raise InputError(f"check setting density-range = {density!r}: expected two "
                             "numbers (min, max) [kg/m³]")
