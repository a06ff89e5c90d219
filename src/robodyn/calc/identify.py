"""`identify`: a robot's inertial parameters, friction, rotor inertia and torque offsets
from recorded runs with measured torques, written back as a URDF and a rotor file.

The runs are opened as every recorded run is (`runs/open.py`: tables, bags, streams;
joints a run lacks held, mimic joints following their leaders, derivatives chosen from
the data). A held-out part (`validate`, or the last `holdout` share of each run) is left
out of the fit. Then (`identification/`): the regressor, the base parameters, per-joint
noise from least squares, weighted least squares with standard errors, and the
physically consistent fit toward the URDF's values. Residuals are reported before (the
URDF's model, what `inverse --trajectory` computes) and after, on both parts.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from robodyn.calc.excite import refusal as excite_refusal
from robodyn.calc.identify_files import rotors_text, urdf_bytes
from robodyn.calc.loading import load, mobile_hint
from robodyn.description.load import load_description
from robodyn.description.packages import Sources
from robodyn.errors import InputError, ModelError, OptionError, one_line
from robodyn.files import check_output, write_bytes, write_text
from robodyn.identification import base as bases
from robodyn.identification import fit, merge, uncertainty
from robodyn.identification import regressor as regressors
from robodyn.identification.merge import carried_parameters, inertial_of
from robodyn.identification.regressor import layout, regressor
from robodyn.identification.result import (
    TRACE_SAMPLES,
    BaseParameter,
    Identification,
    JointValues,
    LinkValues,
    Residuals,
    Trace,
)
from robodyn.runs.open import RunOptions, open_run, parse_smooth, run_units
from robodyn.runs.tables import FloatingPoseError

if TYPE_CHECKING:
    from robodyn.calc.robot import Robot
    from robodyn.identification.base import BaseSet, Determined
    from robodyn.identification.regressor import Layout
    from robodyn.model import ModelJoint, RobotModel

EXCITE = "record a richer run: robodyn excite ROBOT --duration 60 --output excite.csv"
FIXED_ONLY = ("identification is for fixed-base robots today (a floating base's "
              "parameters are not identified)")
FIXED_HINT = "identify a robot whose root link is fixed to the world"
ON_A_STAND = ("right for a run recorded with it held still there (on a test stand); a run "
              "recorded while it stands or walks on its feet cannot be fitted so, and "
              f"{FIXED_ONLY}")
HOLDOUT = 0.3
SATURATED_SHARE = 0.01  # a torque column at its own extreme value this often is clipped
PILE_UP = 8  # ... when that value holds this many times the samples of the next one in
# (a quantized column's top level holds at most ~2.4× the next at a parabolic peak, ~5×
# at a flat quartic one; a clip k quanta below the peak gathers ~2k×)
STILL = 1e-3  # [rad] or [m]: a joint whose positions span no more than this is held


@dataclass
class _Samples:
    """Samples of one or more runs, SI: (N, n) each; measured: (N, n), whether a sample's
    torque of a joint was measured (runs may measure different joints); t: times [s]
    (N,), for the report's plots."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    measured: np.ndarray
    t: np.ndarray | None = None

    def part(self, rows: slice) -> _Samples:
        return _Samples(self.q[rows], self.qd[rows], self.qdd[rows], self.tau[rows],
                        self.measured[rows], None if self.t is None else self.t[rows])

    @staticmethod
    def joined(parts: list[_Samples]) -> _Samples:
        q, qd, qdd, tau, measured = (np.concatenate([getattr(p, k) for p in parts])
                                     for k in ("q", "qd", "qdd", "tau", "measured"))
        return _Samples(q, qd, qdd, tau, measured, _times(parts))


def _times(parts: list[_Samples]) -> np.ndarray | None:
    """The parts' times one after the other: each run starts one median step after the
    previous one ends (None when a part has none)."""
    if any(p.t is None for p in parts):
        return None
    out, end = [], None
    for p in parts:
        t = p.t
        assert t is not None
        if end is not None and len(t):
            step = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
            t = t - t[0] + end + step
        out.append(t)
        end = float(t[-1]) if len(t) else end
    return np.concatenate(out) if out else np.zeros(0)


def read_samples(path: str, robot: Robot, options: RunOptions, notes: list[str]
                 ) -> _Samples:
    """A run's samples with its measured torques, checked.

    Raises:
        InputError: no measured torque, NaN, constant or saturated torque columns.
    """
    try:
        run = open_run(path, robot.model, options)
    except FloatingPoseError as error:
        raise InputError(f"{path}: column '{one_line(error.column)}' is a floating base's "
                         f"pose: {FIXED_ONLY}", FIXED_HINT) from None
    joints = robot.model.joints
    chunks = list(run.chunks)
    if not run.measured:
        raise InputError(f"{path}: the run has no measured torques (tau_<joint> columns, "
                         "or a JointState's effort)", "identify fits the model to them")
    tau = np.concatenate([c.tau for c in chunks if c.tau is not None])
    q = np.concatenate([c.q for c in chunks])
    qd = np.concatenate([c.qd for c in chunks])
    qdd = np.concatenate([c.qdd for c in chunks])
    measured = np.array([j.name in run.measured for j in joints])
    for j, joint in enumerate(joints):
        if not measured[j]:
            continue
        _check_column(path, joint, tau[:, j])
    for where in (q, qd, qdd):
        bad = np.argwhere(~np.isfinite(where))
        if bad.size:
            row, j = bad[0]
            raise InputError(f"{path}: sample {row + 1}: joint '{joints[j].name}' is not "
                             "finite", "remove or fill the gap")
    notes += [f"{path}: {note}" for note in run.notes]
    notes.append(f"{path}: {len(q)} samples; "
                 + (f"derived from q(t) by {run.derivation.describe()}: "
                    f"{len(run.derived)} columns" if run.derived
                    else "q̇ and q̈ as recorded"))
    return _Samples(q, qd, qdd, tau, np.repeat(measured[None, :], len(q), axis=0),
                    np.concatenate([c.t for c in chunks]))


def _check_column(path: str, joint: ModelJoint, tau: np.ndarray) -> None:
    """A measured torque column that cannot be fitted: NaN, constant or saturated (its
    extreme value held by over 1 % of samples, 0.1 % at the effort limit, and piled up
    there: PILE_UP times the samples of the next value in, so that a column logged at a
    coarse resolution, whose top level a peak dwells on, is not taken for clipped)."""
    name = joint.name
    bad = np.flatnonzero(~np.isfinite(tau))
    if bad.size:
        raise InputError(f"{path}: tau_{name}: sample {bad[0] + 1} is not a number "
                         f"({bad.size} such samples)", "remove or fill the gaps")
    if np.ptp(tau) == 0:
        raise InputError(f"{path}: tau_{name}: the measured torque is constant "
                         f"({tau[0]:g}): a dead or unlogged sensor", "check the log")
    effort = joint.effort
    values, counts = np.unique(tau, return_counts=True)  # ≥ 2 values: the column varies
    for extreme, count, inner in ((values[-1], counts[-1], counts[-2]),
                                  (values[0], counts[0], counts[1])):
        share = count / len(tau)
        at_limit = effort is not None and abs(extreme) >= effort
        piled = count > 2 and count > PILE_UP * inner  # not a quantized column's top level
        if piled and (share > SATURATED_SHARE or (at_limit and share > 1e-3)):
            raise InputError(f"{path}: tau_{name}: saturated: {100 * share:.1f} % of samples "
                             f"sit at {extreme:g}", "fit a run that stays within the "
                             "drive's torque range")


def identify(robot: str, trajectories: list[str] | tuple[str, ...] | str, *,
             output: str | None = None, rotors_output: str | None = None,
             validate: str | None = None, holdout: float | str | None = None,
             rotors: str | None = None, offsets: bool = True, smooth: str | float = "auto",
             units: str | Mapping[str, str] | None = None, topic: str | None = None,
             time_source: str = "auto", xacro_args: Mapping[str, str] | None = None,
             package_paths: Mapping[str, str] | None = None,
             base: str = "fixed") -> Identification:
    """Identify a robot's parameters from runs with measured torques.

    Args:
        robot: a URDF or xacro file, or a bundled robot.
        trajectories: the runs to fit (tables, bags, streams) with tau_<joint> columns.
        output: the new URDF to write (None: none); rotors_output: the rotor file.
        validate: a run held out for validation; else `holdout` (a share, 0.3 or "30%";
            default 30 %) of each run's end. Giving both is an OptionError.
        rotors: a rotor side file whose armature and friction are part of the prior.
        offsets: identify a constant torque offset per joint.
        base: "fixed" only: a floating base ("floating", or a URDF whose root joint is
            floating) is refused.

    Returns:
        The Identification, with the residuals before and after on both parts.

    Raises:
        InputError: bad runs (no torques, NaN, constant or saturated torque columns, a
            run of another robot), a run too short or too little excited, outputs over
            an input, a floating-base robot.
    """
    runs = [trajectories] if isinstance(trajectories, str) else list(trajectories)
    if not runs:
        raise InputError("identify needs at least one --trajectory")
    if validate is not None and holdout is not None:
        raise OptionError("--holdout and --validate both say what is held out",
                          "give one: --validate RUN3, or --holdout SHARE of each run")
    share = _share(HOLDOUT if holdout is None else holdout)
    if base != "fixed":
        raise InputError(f"--base {base}: {FIXED_ONLY}", FIXED_HINT)
    try:
        loaded = load(robot, rotors=rotors, xacro_args=xacro_args,
                      package_paths=package_paths)
    except ModelError as error:
        raise _floating_refusal(robot, xacro_args, package_paths) or error from error
    model = loaded.model
    inputs = [model.description.path, *runs, *([validate] if validate else []),
              *([rotors] if rotors else [])]
    for target in (output, rotors_output):
        if target is not None:
            check_output(target, inputs)
    if output is not None and output == rotors_output:
        raise InputError(f"{output}: the URDF and the rotor file cannot be one file")
    defaults = run_units(units)
    options = RunOptions(topic, time_source, defaults, parse_smooth(smooth))
    notes = loading_notes(loaded)
    started = time.perf_counter()
    read = [read_samples(path, loaded, options, notes) for path in runs]
    if validate is not None:
        fit_part, held = _Samples.joined(read), read_samples(validate, loaded, options, notes)
        validation = validate
    else:
        cut = [(len(s.q), round(len(s.q) * (1 - share))) for s in read]
        fit_part = _Samples.joined([s.part(slice(0, c)) for s, (_, c) in zip(read, cut,
                                                                          strict=True)])
        held = _Samples.joined([s.part(slice(c, None)) for s, (_, c) in zip(read, cut,
                                                                         strict=True)])
        validation = f"last {100 * share:g} % of each run"
    found = _identify(loaded, fit_part, held, offsets, runs, notes)
    found.validation = validation
    found.seconds = time.perf_counter() - started
    _write(found, loaded, output, rotors_output, inputs)
    return found


def loading_notes(loaded: Robot) -> list[str]:
    """What loading the robot left to say (as other commands warn of it), a legged or
    wheeled robot's note with identify's own advice: it is fitted fixed at its root."""
    hint = mobile_hint(loaded.model)
    return [mobile_hint(loaded.model, ON_A_STAND) or note if note == hint else note
            for note in loaded.notes]


def _floating_refusal(robot: str, xacro_args: Mapping[str, str] | None,
                      package_paths: Mapping[str, str] | None) -> InputError | None:
    """The error for a robot whose URDF roots it on a floating joint (which Pinocchio's
    fixed-base model refuses), else None (after a model error: read once more)."""

    description = load_description(robot, sources=Sources.of(xacro_args, package_paths))
    for joint in description.joints:
        if joint.type == "floating" and joint.parent == description.root:
            return InputError(f"{description.where(joint.line)}: joint '{joint.name}' is "
                              f"floating: robot '{description.name}' has a floating base, "
                              "and identification is for fixed-base robots today",
                              FIXED_HINT)
    return None


def _share(holdout: float | str) -> float:
    """--holdout as a share in (0, 1): 0.3, "30%", "30 %"."""
    text = str(holdout).strip()
    try:
        value = float(text.rstrip("%").strip()) / (100 if text.endswith("%") else 1)
    except ValueError:
        raise InputError(f"--holdout: '{holdout}' is not a share", "give e.g. 30%") from None
    if not 0 < value < 1:
        raise InputError(f"--holdout: '{holdout}' must be between 0 and 100 %")
    return value


def _identify(loaded: Robot, fit_part: _Samples, held: _Samples, offsets: bool,
              runs: list[str], notes: list[str]) -> Identification:
    """The identification proper on the samples read."""
    model = loaded.model
    where = regressors.layout(model, offsets)
    rows = fit_part.measured  # each sample's measured torques: the runs may differ
    counts = rows.sum(axis=0)
    measured = counts > 0  # what the held-out part lacks only blanks its residuals
    if max(int(rows.sum()), len(fit_part.q)) < 3 * where.size:
        raise InputError(f"{runs[0]}: {len(fit_part.q)} samples are too few to determine "
                         f"{where.size} parameters", richer_run(loaded))
    still = [j.name for j, moving, fitted in zip(model.joints, np.ptp(fit_part.q, axis=0)
                                                 > STILL, measured, strict=True)
             if fitted and not moving]
    if still:
        raise InputError(f"{runs[0]}: joint{'s' * (len(still) > 1)} {', '.join(still)} "
                         f"barely move{'s' * (len(still) == 1)}: the run cannot determine "
                         "their friction, rotor inertia or the bodies they carry",
                         richer_run(loaded))
    prior = regressors.prior_parameters(model, where)
    Y = regressors.regressor(model, where, fit_part.q, fit_part.qd, fit_part.qdd)
    tau = np.where(rows, fit_part.tau, 0.0)
    order = _drivers(model, where)
    rms = np.sqrt((tau**2).sum(axis=0) / np.maximum(counts, 1))
    scale = fit.parameter_scale(where, prior, rms, np.sqrt(np.mean(fit_part.qd**2, axis=0)),
                                np.sqrt(np.mean(fit_part.qdd**2, axis=0)), order)
    moving = np.ptp(fit_part.q, axis=0) > STILL
    held_positions = {int(j): np.unique(fit_part.q[:, j]) for j in np.flatnonzero(~moving)}
    structure = bases.structure(model, where, scale, held=held_positions, measured=measured)
    mask = rows.astype(float)
    used = int(mask.sum())
    bounds, held_blocks = fit.validation_blocks(len(tau))
    plain = bases.determine(bases.summed(bases.block_grams(Y, mask, tau, bounds)), used,
                            structure, scale)
    first = np.zeros(where.size)
    first[structure.independent] = plain.estimate
    residual = (tau - Y @ first) * mask
    noise = np.where(measured,  # no noise claimed for a joint whose torque is not measured
                     fit.joint_noise(residual, len(structure.independent), rms, counts),
                     np.nan)
    weights = regressors.row_weights(fit_part.qd, np.where(measured, noise, 1.0),
                                     regressors.slow_speeds(fit_part.qd))
    weights = weights * mask
    grams = bases.block_grams(Y, weights, tau, bounds)
    normal = bases.summed(grams)
    wls = bases.determine(normal, used, structure, scale)
    fitted = {j.name for j, m in zip(model.joints, measured, strict=True) if m}
    _refuse_unexcited(where, structure, wls, runs[0], fitted, loaded)
    R, z, rest = fit.reduce_data(normal)
    carried = merge.carried_parameters(model, where)
    problem = fit.ConsistentProblem(prior, scale, carried, where)
    counts = np.add.reduceat(np.count_nonzero(weights, axis=1), bounds[:-1])
    choice = fit.choose_prior(problem, grams, held_blocks, counts)
    consistent = problem.solve(normal, choice.weight)
    x = consistent.x
    notes.append(f"prior: the URDF's values, weight λ = {choice.weight:g} (a Gaussian prior "
                 f"whose standard deviation is each parameter's size / √λ); {choice.rule}; "
                 "validation error per λ (1 = the noise): "
                 + ", ".join(f"{w:g}: {e:.4g}" for w, e in zip(choice.grid, choice.errors,
                                                               strict=True))
                 + f"; solved by {consistent.solver}")
    notes += problem.notes
    carries = merge.carries_fixed_links(model, where)
    if carries:
        notes.append("fixed links merged into their moving body; the change is written to "
                     "the moving joint's child link, the fixed links keep their inertials: "
                     + "; ".join(f"{k} carries {', '.join(v)}" for k, v in carries.items()))
    base_rows = [BaseParameter(structure.describe(where.names, j),
                               float(structure.values(prior)[j]), float(wls.estimate[j]),
                               float(wls.standard_error[j]), float(structure.values(x)[j]),
                               bool(wls.determined[j]))
                 for j in range(len(structure.independent))]
    found = Identification(
        robot=model.description.name, source=model.description.path, runs=runs,
        validation="", joints=[j.name for j in model.joints],
        prismatic=tuple(j.type == "prismatic" for j in model.joints),
        fit=_residuals(model, where, fit_part, measured, prior, x, Y),
        holdout=_residuals(model, where, held, measured, prior, x),
        joint_values=_joint_values(model, where, prior, x, noise),
        links=_link_values(model, where, prior, x, carried, consistent.least_eigenvalues,
                           carries),
        base=base_rows, condition=wls.condition, prior_weight=choice.weight,
        solver=consistent.solver, notes=notes, x=x, names=where.names,
        prior_grid=choice.grid, prior_errors=choice.errors, prior_rule=choice.rule)
    spread = uncertainty.posterior(R, z, rest, x, scale, choice.weight, used,
                                   len(structure.independent))
    return found.with_spreads(uncertainty.link_spreads(spread, x, carried, where),
                              uncertainty.joint_spreads(spread, where))


def _drivers(model: RobotModel, where: Layout) -> list[int]:
    """Per model joint of the layout, the user joint that drives it."""
    by_name = {j.name: j for j in model.every_joint}
    out = []
    for name in where.joints:
        joint = by_name[name]
        user = joint.position if joint.position is not None else joint.driver
        assert user is not None  # a mimic joint has a driver
        out.append(user)
    return out


def _refuse_unexcited(where: Layout, structure: BaseSet, wls: Determined, run: str,
                      fitted: set[str], robot: Robot) -> None:
    """A run that leaves a measured joint's friction or offset, or most of the base
    parameters, undetermined is refused, naming them (a held joint's keep the prior);
    the hint names --no-offsets when offsets are among them, and excite only for a
    robot excite does not refuse."""
    names = where.names
    words = [structure.describe(names, j) for j, ok in enumerate(wls.determined) if not ok]
    joint_terms = [w for w in words if w.split(":")[0] in ("viscous", "coulomb", "offset")
                   and w.split(" ")[0].split(":", 1)[1] in fitted]
    if joint_terms or len(words) > len(wls.determined) / 2:
        shown = joint_terms or words
        more = f" and {len(shown) - 6} more" if len(shown) > 6 else ""
        offsets = any(w.startswith("offset:") for w in shown)
        raise InputError(f"{run}: the run does not determine {', '.join(shown[:6])}{more} "
                         f"(standard error above their size; condition number "
                         f"{wls.condition:.3g})", richer_run(robot, offsets))


def richer_run(robot: Robot, offsets: bool = False) -> str:
    """What to do about a run that determines too little: fit no offsets (when they are
    among what it misses), or record a richer run, by excite unless excite refuses the
    robot (then why)."""
    refused = excite_refusal(robot)
    record = EXCITE if refused is None else (
        "record a richer run (robodyn excite cannot make one for this robot: "
        f"{refused.split(': ', 1)[-1]})")
    if not offsets:
        return record
    return f"fit no torque offsets (--no-offsets: they stay 0), or {record}"


def _residuals(model: RobotModel, where: Layout, part: _Samples, measured: np.ndarray,
               prior: np.ndarray, x: np.ndarray, Y: np.ndarray | None = None) -> Residuals:
    """RMS and peak of τ_meas − Y x before (URDF) and after (identified), per joint over
    the samples that measure it (of the joints `measured` marks; NaN for the others)."""
    if len(part.q) == 0:
        empty = np.full(len(measured), np.nan)
        return Residuals(0, empty, empty, empty, empty)
    if Y is None:
        Y = regressor(model, where, part.q, part.qd, part.qdd)

    mask = part.measured & measured[None, :]
    counts = mask.sum(axis=0)
    seen = counts > 0

    def stats(parameters: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        error = np.where(mask, part.tau - Y @ parameters, 0.0)
        rms = np.sqrt((error**2).sum(axis=0) / np.maximum(counts, 1))
        peak = np.abs(error).max(axis=0)
        return np.where(seen, rms, np.nan), np.where(seen, peak, np.nan)

    before, after = stats(prior), stats(x)
    keep = slice(0, TRACE_SAMPLES)
    t = part.t[keep] if part.t is not None else np.arange(min(len(part.q), TRACE_SAMPLES))
    trace = Trace(t, np.where(mask[keep], part.tau[keep], np.nan), Y[keep] @ prior,
                  Y[keep] @ x, len(part.q))
    return Residuals(len(part.q), before[0], before[1], after[0], after[1], trace)


def _joint_values(model: RobotModel, where: Layout, prior: np.ndarray, x: np.ndarray,
                  noise: np.ndarray) -> list[JointValues]:
    """Friction, armature and offset per user joint, URDF → identified."""
    out = []
    index = {name: j for j, name in enumerate(where.joints)}
    for u, joint in enumerate(model.joints):
        j = index[joint.name]

        def pair(kind: str, j: int = j) -> tuple[float, float]:
            column = where.joint_column(kind, j)
            return float(prior[column]), float(x[column])

        offset = (0.0, 0.0)
        if where.offsets:
            column = where.offset_column(u)
            offset = (float(prior[column]), float(x[column]))
        out.append(JointValues(joint.name, float(noise[u]), pair("viscous"),
                               pair("coulomb"), pair("armature"), offset))
    return out


def _link_values(model: RobotModel, where: Layout, prior: np.ndarray, x: np.ndarray,
                 carried: np.ndarray, least: np.ndarray,
                 carries: dict[str, list[str]]) -> list[LinkValues]:
    """Per moving joint's child link, mass, COM and principal moments before → after."""
    out = []
    for k, link in enumerate(where.links):
        s = where.body_slice(k)
        old, new = inertial_of(prior[s] - carried[k]), inertial_of(x[s] - carried[k])
        out.append(LinkValues(link, (old.mass, new.mass), (old.com, new.com),
                              (tuple(old.principal()), tuple(new.principal())),
                              float(least[k]), tuple(carries.get(link, ()))))
    return out


def _write(found: Identification, loaded: Robot, output: str | None,
           rotors_output: str | None, inputs: list[str]) -> None:
    """The new URDF and rotor file, atomically, never over an input."""
    model = loaded.model
    where = layout(model, bool(found.names and found.names[-1].startswith("offset:")))
    x = found.x
    carried = carried_parameters(model, where)
    links = {link: inertial_of(x[where.body_slice(k)] - carried[k])
             for k, link in enumerate(where.links)}
    dynamics = {name: (float(x[where.joint_column("viscous", j)]),
                       float(x[where.joint_column("coulomb", j)]))
                for j, name in enumerate(where.joints)}
    armature = {name: float(x[where.joint_column("armature", j)])
                for j, name in enumerate(where.joints)}
    offsets = ({name: float(x[where.offset_column(j)])
                for j, name in enumerate(where.user_joints)} if where.offsets else {})
    if output is not None:
        description = model.description
        from_xacro = description.source_map is not None
        data = urdf_bytes(description.path, description.text, links, dynamics, from_xacro)
        write_bytes(output, data, inputs)
        found.outputs["urdf"] = output
        if from_xacro:
            found.notes.append(f"{output}: the expanded URDF of the xacro file "
                               f"{description.path} with the identified values (the xacro "
                               "source is not changed: carry them into its macros or "
                               "properties)")
    if rotors_output is not None:
        write_text(rotors_output, rotors_text(", ".join(found.runs), armature, offsets),
                   inputs)
        found.outputs["rotors"] = rotors_output
