"""The Python API: what every robodyn command computes, without a subprocess.

    >>> import robodyn
    >>> robot = robodyn.load("ir6", payload="2 kg")
    >>> result = robot.inverse(q="0, -90 deg, 90 deg, 0, 0, 0", qdd="1 1 1 0 0 0", terms=True)
    >>> result["tau"], result.units["tau"]

Values may be text as a user types it (units allowed), plain numbers in SI units, or
{joint: value} maps; files are paths as text or `pathlib.Path`s. The checks and errors
are those of the command line, which only parses strings into these functions and
renders what they return.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from robodyn import __version__
from robodyn.calc.loading import load
from robodyn.calc.loading import make_payload as make_payload  # the API's too
from robodyn.calc.robot import Loads, Robot
from robodyn.description.packages import Sources
from robodyn.errors import InputError
from robodyn.files import path_text
from robodyn.results import Result, column
from robodyn.values import units
from robodyn.values.coerce import Value, as_vector
from robodyn.values.vectors import parse_matrix

if TYPE_CHECKING:  # imported on use below, so one-off calculations do not pay for them
    from robodyn.changes.record import DiffResult
    from robodyn.checks.fix import FixPlan
    from robodyn.checks.options import CheckOptions
    from robodyn.findings import CheckReport
    from robodyn.identification.result import Identification

# Dispatch points: each entry point below for a capability a one-off calculation never
# uses (forward by hand, check, fix, diff, identify) imports its module when called, so
# `robodyn gravity` does not load it.


def forward_by_hand(mass_matrix: np.ndarray | str, bias: Value, gravity: Value, tau: Value,
                    external: Value | None = None) -> Result:
    """q̈ of M q̈ = τ − c − g − τ_ext for numbers given by hand (no URDF).

    Args:
        mass_matrix: M, symmetric positive definite [kg·m²] (an array, rows, or text
            "4 1; 1 2" as on the command line); bias: c = C q̇; gravity: g;
            tau: τ; external: τ_ext = Jᵀ F_ext (all [N·m]).
    """
    from robodyn.dynamics.forward import solve_forward  # dispatch point (see above)

    if isinstance(mass_matrix, str):  # as the command line's --mass-matrix: "4 1; 1 2"
        M = parse_matrix(mass_matrix, "--mass-matrix")
    else:
        try:
            M = np.asarray(mass_matrix, dtype=float)
        except (TypeError, ValueError):
            raise InputError("--mass-matrix: expected a square matrix of numbers [kg·m²]",
                             "give a NumPy array, a list of rows, or \"4 1; 1 2\"") from None

    def vector(value: Value | None, what: str) -> np.ndarray | None:
        return None if value is None else as_vector(value, units.TORQUE, what)

    qdd = solve_forward(M, as_vector(bias, units.TORQUE, "--bias"),
                        as_vector(gravity, units.TORQUE, "--gravity-torque"),
                        as_vector(tau, units.TORQUE, "--tau"),
                        vector(external, "--external-torque"))
    names = [f"joint {i + 1}" for i in range(len(qdd))]
    result = Result("forward", "(hand-entered M, c, g)", names,
                    [column("qdd", "q̈", qdd, [units.ANGULAR_ACCELERATION] * len(qdd))],
                    {"equation": "M qdd = tau - c - g - tau_ext (Cholesky solve)"})
    result.inputs = {"mass_matrix": M.tolist(), "versions": {"robodyn": __version__}}
    result.notes.append("units: M [kg·m²], c, g, τ [N·m] give q̈ [rad/s²] "
                        "(any consistent set works)")
    return result


def check(paths: str | list[str], *, xacro_args: Mapping[str, str] | None = None,
          package_paths: Mapping[str, str] | None = None, **settings: Any) -> CheckReport:
    """Lint URDFs and run the engineering diagnostics, as `robodyn check` does.

    Args:
        paths: URDF or xacro files, folders (searched for *.urdf and *.urdf.xacro) or
            bundled robots' names.
        xacro_args, package_paths: as for `load`.
        settings: `checks.options.CheckOptions` fields (samples, seed, integrator, dt,
            duration, gravity, payload, lock, select, ignore, jobs …), the loads as for
            `load` (payload "5 kg" with payload_frame, payload_com, payload_inertia;
            gravity [m/s²]); no pyproject.toml is read.

    Returns:
        The `CheckReport`: `findings`, `exit_code(fail_on)`, `summary()`.
    """
    from robodyn.checks.options import CheckOptions  # dispatch point (see above)
    from robodyn.checks.runner import check_paths, find_urdfs

    given = [paths] if isinstance(paths, str | os.PathLike) else list(paths)
    found = find_urdfs([path_text(path) for path in given])
    sources = Sources.of(xacro_args, package_paths)
    return check_paths(found, CheckOptions(**_loads(settings), sources=sources))


def _loads(settings: dict[str, Any]) -> dict[str, Any]:
    """Check settings with the loads given as `load` and `report` take them: `payload` a
    mass ("5 kg", or kg; with payload_frame, payload_com, payload_inertia) or a
    `model.Payload`, `gravity` text or numbers [m/s²]; the rest as they are."""
    from robodyn.model import Payload

    settings = dict(settings)
    details = {key: settings.pop(key) for key in ("payload_frame", "payload_com",
                                                   "payload_inertia") if key in settings}
    payload = settings.get("payload")
    if not isinstance(payload, Payload) and (payload is not None or details):
        settings["payload"] = make_payload(payload, details.get("payload_frame"),
                                           details.get("payload_com"),
                                           details.get("payload_inertia"))
    if settings.get("gravity") is not None:
        settings["gravity"] = tuple(float(v) for v in as_vector(
            settings["gravity"], units.ACCELERATION, "gravity", 3))
    return settings


def fix(robot: str, options: CheckOptions | None = None, *, from_meshes: bool = False,
        **settings: Any) -> FixPlan:
    """Plan the sure corrections of a URDF's mass properties, as `robodyn fix` does.

    Nothing is written: the plan holds the corrected bytes.

    Args:
        robot: a .urdf path or a bundled robot's name.
        from_meshes: each link's inertia from its collision (else visual) mesh filled
            with its mass, instead of the rules' sure corrections (a link whose mesh is
            missing or open is refused, with the reason).
        settings: `checks.options.CheckOptions` fields (density_range, min_mass,
            triangle_tolerance, ignore …); no pyproject.toml is read.
        options: those settings as one `checks.options.CheckOptions` instead.

    Returns:
        The `checks.fix.FixPlan`: `corrections` (each finding with the attribute
        changes answering it), `unfixed` (with why), `remaining` (the link rules'
        findings on the corrected file), `fixed` (bytes), `diff()`, `exit_code(fail_on)`.
    """
    from robodyn.checks.fix import plan_fixes  # dispatch point
    from robodyn.checks.options import CheckOptions

    if options is not None and settings:
        raise TypeError("fix: give options= or settings, not both")
    chosen = options if options is not None else CheckOptions(**_loads(settings))
    return plan_fixes(path_text(robot), chosen, from_meshes=from_meshes)


def excite(robot: str, *, xacro_args: Mapping[str, str] | None = None,
           package_paths: Mapping[str, str] | None = None, **options: Any) -> Result:
    """An excitation trajectory for identification, as `robodyn excite` computes it.

    Args:
        robot: a URDF or xacro file or a bundled robot's name; xacro_args,
            package_paths: as for `load`.
        options: `Robot.excite`'s: duration [s], harmonics, base_frequency [Hz], rate
            [Hz], seed, margin, acceleration_limit, output (.csv or .parquet).

    Returns:
        The summary `Result` (condition number, random trajectories' median, the shares
        of the limits used per joint).
    """
    return load(robot, xacro_args=xacro_args, package_paths=package_paths).excite(**options)


def diff(old: str, new: str, **options: Any) -> DiffResult:
    """What a change to a robot does, as `robodyn diff` computes it: see
    `robodyn.calc.diff.diff` for the options; returns its `DiffResult`. (Imported on
    use, so one-off calculations do not pay for it.)"""
    from robodyn.calc.diff import diff as compute  # dispatch point

    return compute(path_text(old), path_text(new), **options)


def identify(robot: str, trajectories: str | list[str] | tuple[str, ...], **options: Any
             ) -> Identification:
    """A robot's parameters fitted to recorded runs, as `robodyn identify` computes them:
    see `robodyn.calc.identify.identify` for the options; returns its `Identification`.
    (Imported on use.)"""
    from robodyn.calc.identify import identify as compute  # dispatch point

    runs = (path_text(trajectories) if isinstance(trajectories, str | os.PathLike)
            else [path_text(run) for run in trajectories])
    return compute(path_text(robot), runs, **options)


__all__ = ["Loads", "Robot", "check", "diff", "excite", "fix", "forward_by_hand", "identify",
           "load"]
