"""`Identification`: what `robodyn identify` found, the record its renderers read."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Residuals:
    """Per joint RMS and peak |τ_meas − τ_model| of a set of samples [N·m] or [N]
    (NaN for a joint without measured torque).

    Attributes:
        samples: how many samples; rms_before, peak_before: the URDF's model;
        rms_after, peak_after: the identified model.
    """

    samples: int
    rms_before: np.ndarray
    peak_before: np.ndarray
    rms_after: np.ndarray
    peak_after: np.ndarray


@dataclass(frozen=True)
class JointValues:
    """A joint's friction, rotor inertia and offset, before → after (SI).

    Attributes:
        name: the joint; noise: its torque noise σ estimated from the fit [N·m].
        viscous, coulomb, armature, offset: (URDF, identified) each.
    """

    name: str
    noise: float
    viscous: tuple[float, float]
    coulomb: tuple[float, float]
    armature: tuple[float, float]
    offset: tuple[float, float]


@dataclass(frozen=True)
class LinkValues:
    """A link's mass properties, URDF → identified: mass [kg], centre of mass [m] (link
    frame) and principal moments [kg·m²], and the fixed links merged into its body."""

    name: str
    mass: tuple[float, float]
    com: tuple[tuple[float, ...], tuple[float, ...]]
    principal: tuple[tuple[float, ...], tuple[float, ...]]
    least_eigenvalue: float
    carries: tuple[str, ...] = ()


@dataclass(frozen=True)
class BaseParameter:
    """One combination of parameters the torques determine.

    Attributes:
        words: the combination ("Izz:shoulder_link + armature:shoulder_pan").
        prior: its URDF value; least_squares: the weighted least-squares estimate with
        standard_error; consistent: the physically consistent fit's value;
        determined: whether the run determines it (standard error below its size).
    """

    words: str
    prior: float
    least_squares: float
    standard_error: float
    consistent: float
    determined: bool


@dataclass
class Identification:
    """The outcome of `identify`.

    Attributes:
        robot: the robot's name; source: its file; runs: the runs fitted; validation:
            the held-out run, or "last 30 % of each run".
        joints: the user's joints.
        fit, holdout: residuals on the fitted and the held-out samples.
        joint_values, links, base: the parameters, per joint, per link, per base
            combination.
        condition: the weighted base regressor's condition number (columns scaled by
            their sizes); prior_weight: λ, chosen from prior_grid (the validation
            error of each in prior_errors) by prior_rule; solver: the SDP's solver.
        outputs: the files written ("urdf", "rotors").
        notes: what was chosen and why (derivatives, held joints, prior, rule).
        seconds: wall time of the identification proper.
        x: the identified parameters (regressor layout); names: their names.
    """

    robot: str
    source: str
    runs: list[str]
    validation: str
    joints: list[str]
    fit: Residuals
    holdout: Residuals
    joint_values: list[JointValues]
    links: list[LinkValues]
    base: list[BaseParameter]
    condition: float
    prior_weight: float
    solver: str
    outputs: dict[str, str | None] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0
    x: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    names: tuple[str, ...] = field(default=(), repr=False)
    prior_grid: tuple[float, ...] = ()
    prior_errors: tuple[float, ...] = ()
    prior_rule: str = ""

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: SI numbers, None for NaN."""

        def clean(value: Any) -> Any:
            if isinstance(value, np.ndarray):
                return [clean(v) for v in value.tolist()]
            if isinstance(value, list | tuple):
                return [clean(v) for v in value]
            if isinstance(value, float | np.floating):
                return float(value) if np.isfinite(value) else None
            if isinstance(value, np.bool_):
                return bool(value)
            return value

        def residuals(r: Residuals) -> dict[str, Any]:
            return {"samples": r.samples, "per_joint": [
                {"joint": name, "rms_before": clean(r.rms_before[j]),
                 "peak_before": clean(r.peak_before[j]), "rms_after": clean(r.rms_after[j]),
                 "peak_after": clean(r.peak_after[j])}
                for j, name in enumerate(self.joints)]}

        return {
            "command": "identify", "robot": self.robot, "source": self.source,
            "runs": self.runs, "validation": self.validation,
            "fit": residuals(self.fit), "holdout": residuals(self.holdout),
            "joints": [{key: clean(value) for key, value in vars(v).items()}
                       for v in self.joint_values],
            "links": [{key: clean(value) for key, value in vars(v).items()}
                      for v in self.links],
            "base_parameters": [{key: clean(value) for key, value in vars(b).items()}
                                for b in self.base],
            "condition_number": clean(self.condition), "prior_weight": self.prior_weight,
            "prior": {"weight": self.prior_weight, "grid": list(self.prior_grid),
                      "validation_errors": clean(list(self.prior_errors)),
                      "rule": self.prior_rule},
            "solver": self.solver, "outputs": self.outputs, "notes": self.notes,
            "seconds": round(self.seconds, 3),
        }
