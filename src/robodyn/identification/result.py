"""`Identification`: what `robodyn identify` found, the record its renderers read."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from robodyn.identification.uncertainty import JointSpread, LinkSpread, Spread

Json = None | bool | int | float | str | list["Json"] | dict[str, "Json"]
TRACE_SAMPLES = 65536  # the samples of each part a report's plots keep, the first ones


@dataclass(frozen=True)
class Trace:
    """A part's torques kept for the report's plots: its first `TRACE_SAMPLES` samples.

    Attributes:
        t: times [s] (N,), the runs of a part one after the other; measured: τ_meas
        (N, n) [N·m] or [N]; before, after: the URDF's and the identified model's τ;
        total: the part's samples (N is fewer when it was cut).
    """

    t: np.ndarray
    measured: np.ndarray
    before: np.ndarray
    after: np.ndarray
    total: int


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
    trace: Trace | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True)
class JointValues:
    """A joint's friction, rotor inertia and offset, before → after (SI).

    Attributes:
        name: the joint; noise: its torque noise σ estimated from the fit [N·m] (NaN for
            a joint whose torque the runs do not measure).
        viscous, coulomb, armature, offset: (URDF, identified) each.
    """

    name: str
    noise: float
    viscous: tuple[float, float]
    coulomb: tuple[float, float]
    armature: tuple[float, float]
    offset: tuple[float, float]
    spread: JointSpread | None = None


@dataclass(frozen=True)
class LinkValues:
    """A link's mass properties, URDF → identified: mass [kg], centre of mass [m] (link
    frame) and principal moments [kg·m²] (ascending), and the fixed links merged into
    its body; `spread`: the identified values' standard errors and which of them the
    runs determine (`identification/uncertainty.py`)."""

    name: str
    mass: tuple[float, float]
    com: tuple[tuple[float, ...], tuple[float, ...]]
    principal: tuple[tuple[float, ...], tuple[float, ...]]
    least_eigenvalue: float
    carries: tuple[str, ...] = ()
    spread: LinkSpread | None = None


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
        prismatic: per user joint, whether it is prismatic (the plots' units).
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
    prismatic: tuple[bool, ...] = ()
    prior_grid: tuple[float, ...] = ()
    prior_errors: tuple[float, ...] = ()
    prior_rule: str = ""

    def with_spreads(self, links: list[LinkSpread],
                     joints: dict[str, JointSpread]) -> Identification:
        """This identification with each link's and joint's standard errors."""
        return replace(self, links=[replace(v, spread=spread) for v, spread
                                    in zip(self.links, links, strict=True)],
                       joint_values=[replace(v, spread=joints.get(v.name))
                                     for v in self.joint_values])

    def as_dict(self) -> dict[str, Json]:
        """JSON-ready: SI numbers, None for NaN."""

        def residuals(r: Residuals) -> dict[str, Json]:
            return {"samples": r.samples, "per_joint": [
                {"joint": name, "rms_before": clean(r.rms_before[j]),
                 "peak_before": clean(r.peak_before[j]), "rms_after": clean(r.rms_after[j]),
                 "peak_after": clean(r.peak_after[j])}
                for j, name in enumerate(self.joints)]}

        return {
            "command": "identify", "robot": self.robot, "source": self.source,
            "runs": clean(self.runs), "validation": self.validation,
            "fit": residuals(self.fit), "holdout": residuals(self.holdout),
            "joints": [_joint_dict(v) for v in self.joint_values],
            "links": [_link_dict(v) for v in self.links],
            "base_parameters": [{key: clean(value) for key, value in vars(b).items()}
                                for b in self.base],
            "condition_number": clean(self.condition), "prior_weight": self.prior_weight,
            "prior": {"weight": self.prior_weight, "grid": list(self.prior_grid),
                      "validation_errors": clean(list(self.prior_errors)),
                      "rule": self.prior_rule},
            "solver": self.solver, "outputs": clean(self.outputs), "notes": clean(self.notes),
            "seconds": round(self.seconds, 3),
        }


JsonLike = (np.ndarray | np.floating | np.bool_ | float | int | str | bool | None
            | Sequence["JsonLike"] | Mapping[str, "JsonLike"])


def clean(value: JsonLike) -> Json:
    """A value as JSON: numpy arrays as lists, NaN and infinities as None."""
    if isinstance(value, np.ndarray):
        return [clean(v) for v in value.tolist()]
    if isinstance(value, list | tuple):
        return [clean(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): clean(v) for k, v in value.items()}
    if isinstance(value, np.bool_ | bool):
        return bool(value)
    if isinstance(value, float | np.floating):
        return float(value) if np.isfinite(value) else None
    if isinstance(value, int | str) or value is None:
        return value
    return [clean(v) for v in value]  # any other sequence


def _spread_dict(spreads: dict[str, Spread]) -> dict[str, Json]:
    """{"standard_error": {name: σ}, "determined": {name: bool}}, a list for a vector
    (COM, principal moments), a number for a scalar."""
    def pick(values: tuple[float, ...] | tuple[bool, ...]) -> Json:
        return clean(values[0] if len(values) == 1 else values)

    return {"standard_error": {k: pick(s.error) for k, s in spreads.items()},
            "determined": {k: pick(s.determined) for k, s in spreads.items()}}


def _link_dict(v: LinkValues) -> dict[str, Json]:
    """A link's record: URDF → identified values; their standard errors, None where none
    was computed; `determined` False where the runs leave a value to the prior."""
    out: dict[str, Json] = {"name": v.name, "mass": clean(v.mass), "com": clean(v.com),
                            "principal": clean(v.principal),
                            "least_eigenvalue": clean(v.least_eigenvalue),
                            "carries": clean(v.carries)}
    if v.spread is None:
        out.update({"standard_error": None, "determined": None})
    else:
        out.update(_spread_dict({"mass": v.spread.mass, "com": v.spread.com,
                                 "principal": v.spread.principal}))
    return out


def _joint_dict(v: JointValues) -> dict[str, Json]:
    """A joint's record: noise, URDF → identified friction, armature, offset; their
    standard errors and whether the runs determine them."""
    out: dict[str, Json] = {"name": v.name, "noise": clean(v.noise),
                            "viscous": clean(v.viscous), "coulomb": clean(v.coulomb),
                            "armature": clean(v.armature), "offset": clean(v.offset)}
    if v.spread is None:
        out.update({"standard_error": None, "determined": None})
    else:
        out.update(_spread_dict({"viscous": v.spread.viscous, "coulomb": v.spread.coulomb,
                                 "armature": v.spread.armature, "offset": v.spread.offset}))
    return out
