"""A robot ready for calculations: the `Robot` that `robodyn.load` returns.

Each method is one command's calculation: it takes values as text with units, SI
numbers or {joint: value} maps, runs the dynamics, and returns a `Result` that records
the inputs it was computed for.

A method that needs a big capability (a floating base and contacts, forward dynamics, a
wrench, a run, a simulation, an excitation) imports the calc module that has it where it
is used: those imports are the dispatch points, so a one-off `gravity` on a fixed base
loads none of them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from robodyn import __version__
from robodyn.calc import joint_listing
from robodyn.calc.limits import outside_limits
from robodyn.calc.options import FRICTION_COEFFICIENT
from robodyn.calc.posture import Posture, joint_state
from robodyn.dynamics.terms import InverseTerms, gravity_torques, inverse_dynamics, joint_offsets
from robodyn.errors import InputError, ModelError, NameNotFound
from robodyn.files import path_text
from robodyn.model import Loads, RobotModel, build_model
from robodyn.results import Result, column, format_number
from robodyn.values import units
from robodyn.values.coerce import Value, as_joint_vector, as_scalar
from robodyn.values.vectors import JOINT_QUANTITY_KINDS

if TYPE_CHECKING:
    from typing import TextIO

    import numpy.typing as npt

    from robodyn.dynamics.base import BaseState
    from robodyn.dynamics.contacts import Balance, Contact, ContactMotion
    from robodyn.dynamics.wrench import Wrench
    from robodyn.runs.stream import StateValues

    # a joint state: a file, "-" for stdin, a text stream, or what `read_state` returns
    JointState = str | TextIO | StateValues

WRENCH_CONVENTION = "exerted by the robot on its environment; tau includes J^T F"
UNLIMITED = ("effort_limit", "effort_ratio")  # NaN where a joint has no limit (∞: a tiny one)
UNMEASURED = ("tau_measured", "residual")  # NaN where a joint's torque was not measured
_INDETERMINATE = ("the contacts are statically indeterminate: the forces shown are the "
                  "minimum-norm solution; \"held\" asks whether "
                  "any distribution inside the friction cones exists, and when one does the "
                  "joint torques can move within the range shown over those")


class Robot:
    """A robot ready for calculations: its description, Pinocchio model and loads.

    Attributes:
        model: the `RobotModel` (description, Pinocchio model and data, joints).
        loads: the loads it carries.
    """

    def __init__(self, model: RobotModel, loads: Loads, mimic: bool = True,
                 source: str | None = None) -> None:
        self.model = model
        self.loads = loads
        self.source = source or model.description.path
        self._mimic = mimic
        self._positional = False

    @property
    def name(self) -> str:
        """The robot's name in its URDF."""
        return self.model.description.name

    @property
    def joints(self) -> list[str]:
        """The joints every vector has one value for, in order (the URDF file's)."""
        return self.model.names

    @property
    def notes(self) -> list[str]:
        """What loading the URDF and building its model left to say."""
        return list(self.model.description.notes) + self.model.notes

    @cached_property
    def unloaded(self) -> RobotModel:
        """The same robot without its payload."""
        return build_model(self.model.description, gravity=self.loads.gravity,
                           armature=self.loads.armature, mimic=self._mimic,
                           base=self.model.base, friction=self.loads.joint_friction)

    # ---------------------------------------------------------------- inputs

    def values(self, value: Value | None, quantity: str, what: str | None = None,
               missing: float = 0.0) -> np.ndarray:
        """One SI value per joint for a quantity ("q", "qd", "qdd", "tau"); joints a
        name=value form leaves out get `missing`.

        Raises:
            InputError: a bad value; a name that is no joint, or a mimic joint's (it
                follows its driver and takes no value: the message says whom and how).
        """
        try:
            return as_joint_vector(value, self.joints, self.model.prismatic, quantity,
                                   what or quantity, missing)
        except NameNotFound as missing:
            raise self.model.unknown_joint(missing, what or quantity) from None

    def make_wrench(self, frame: str | None = None, force: Value | None = None,
                    moment: Value | None = None, reference: str = "local-world-aligned",
                    what: str = "--frame") -> Wrench | None:
        """A wrench the robot exerts at a frame (default: its end effector), or None."""
        if force is None and moment is None:
            if frame is not None:
                raise InputError(f"{what} '{frame}' needs a force and/or a moment",
                                 "give --force and/or --moment")
            return None
        from robodyn.calc.wrenches import wrench_at  # dispatch point: a wrench

        return wrench_at(self.model, frame, force, moment, reference, what)

    # ---------------------------------------------------------------- calculations

    def read_state(self, source: str | TextIO = "-") -> StateValues:
        """The first joint state of a file, of stdin ("-") or of a text stream:
        `ros2 topic echo` output, JSON, or a {joint: value} map (`runs.stream`).

        Returns:
            An `runs.stream.StateValues`: q, qd, tau as {joint: value} maps of this robot's
            joints (qd, tau None when the state gives none); pass them as the q, qd and
            measured (inverse, gravity) or tau (forward) arguments.
        """
        source = path_text(source)
        if not isinstance(source, str) and not hasattr(source, "read"):
            raise InputError(f"read_state: expected a joint state file, \"-\" (stdin) or a "
                             f"text stream, got {type(source).__name__}",
                             "give positions as q= (text, numbers or a {joint: value} map)")
        from robodyn.runs.stream import read_state  # dispatch point: JSON, YAML readers

        return read_state(source, self.joints)

    def inverse(self, q: Value | None = None, qd: Value | None = None,
                qdd: Value | None = None, *,
                frame: str | None = None, force: Value | None = None,
                moment: Value | None = None, reference: str = "local-world-aligned",
                terms: bool = False, matrices: bool = False, base_pose: Value | None = None,
                base_twist: Value | None = None, base_acc: Value | None = None,
                contacts: list[str] | None = None,
                friction_coefficient: float = FRICTION_COEFFICIENT,
                measured: Value | None = None, state: JointState | None = None,
                srdf: str | None = None, stance: str | None = None) -> Result:
        """Joint torques τ a state requires [N·m] or [N]: inverse dynamics.

        Args:
            q: joint positions [rad] or [m]; qd: velocities [rad/s] or [m/s];
                qdd: accelerations [rad/s²] or [m/s²] (default 0).
            frame, force, moment, reference: a wrench the robot exerts at a frame
                (force [N], moment [N·m]), which τ then balances (Jᵀ F).
            terms: add columns M q̈, C q̇, g, Jᵀ F_ext, τ_f (and −Jᵀ f of the contacts),
                summing to τ.
            matrices: add M(q) and C(q, q̇).
            base_pose, base_twist, base_acc: a floating base's pose ("x y z roll pitch
                yaw" or x y z qx qy qz qw), twist and acceleration, world axes.
            contacts: frames where the environment carries a floating robot ("FRAME",
                "FRAME:point" or "FRAME:6d"); their forces balance the base.
            friction_coefficient: μ the contacts' friction ratios are judged against.
            measured: measured torques [N·m] or [N] (a joint state's effort), shown
                beside τ with the residual τ_meas − τ; joints a {name: value} map
                leaves out are not measured (no value, no residual).
            state, srdf, stance: as for `gravity` (the state's velocities are q̇ unless
                `qd` is given; its efforts are `measured`).
        """
        friction_coefficient = contact_friction(friction_coefficient)
        given = self.posture(q, ("qd", "qdd", "measured"), state=state, srdf=srdf,
                             stance=stance, qd=qd, qdd=qdd, base_pose=base_pose)
        q, qd, qdd, base_pose = given.q, given.qd, given.qdd, given.base_pose
        measured = given.measured if measured is None else measured
        vectors = self._state(q, qd=qd, qdd=qdd)
        applied = self.make_wrench(frame, force, moment, reference)
        base, touching = self._body(base_pose, base_twist, base_acc, contacts)
        parts = inverse_dynamics(self.model, vectors["q"], vectors["qd"], vectors["qdd"],
                                 wrench=applied, friction=self.loads.friction, base=base,
                                 contacts=touching, friction_coefficient=friction_coefficient)
        kinds = self._kinds("tau")
        columns = [column("tau", "τ", parts.tau, kinds)]
        if terms:
            columns += [column("inertial", "M q̈", parts.inertial, kinds),
                        column("coriolis", "C q̇", parts.coriolis, kinds),
                        column("gravity", "g", parts.gravity, kinds),
                        column("external", "Jᵀ F_ext", parts.external, kinds),
                        column("friction", "τ_f", parts.friction, kinds)]
            if touching:
                columns.append(column("contact", "−Jᵀ f_contacts", parts.contact, kinds))
        columns += self._measured(measured, parts.tau)
        result = self._result("inverse", columns, vectors, applied, base=base,
                              contacts=touching)
        self._whole_body(result, vectors["q"], base, parts.base_wrench, parts.balance,
                         friction_coefficient, parts.contact_motion)
        if parts.balance is not None and parts.balance.redundant:
            result.notes.append(_INDETERMINATE)
        if matrices:
            result.matrices["mass_matrix"] = ("M(q) [SI]", parts.mass_matrix)
            result.matrices["coriolis_matrix"] = ("C(q, q̇) [SI]", parts.coriolis_matrix)
        return _told(_finished(result, self.model), given)

    def forward(self, q: Value | None = None, qd: Value | None = None,
                tau: Value | None = None, *,
                frame: str | None = None, force: Value | None = None,
                moment: Value | None = None, reference: str = "local-world-aligned",
                base_pose: Value | None = None, base_twist: Value | None = None,
                contacts: list[str] | None = None, state: JointState | None = None,
                srdf: str | None = None, stance: str | None = None) -> Result:
        """Joint accelerations q̈ [rad/s²] or [m/s²] that torques τ produce at (q, q̇).

        A floating base is unactuated: its acceleration (world axes) is in the result's
        info; with contacts (held still by the environment), so are their forces.
        `state`, `srdf` and `stance` are as for `gravity` (a state's velocities are q̇
        and its efforts τ, unless `qd` or `tau` is given).

        Raises:
            ModelError: the mass matrix is singular (joints that move no mass).
            OptionError: a state without efforts and no `tau`.
        """
        given = self.posture(q, ("qd", "tau"), state=state, srdf=srdf, stance=stance,
                             qd=qd, tau=tau, base_pose=base_pose)
        q, qd, tau, base_pose = given.q, given.qd, given.tau, given.base_pose
        vectors = self._state(q, qd=qd, tau=tau)
        applied = self.make_wrench(frame, force, moment, reference)
        # forward_motion refuses contacts of a fixed base, naming them
        base, touching = self._body(base_pose, base_twist, contacts=contacts,
                                    refuse_fixed=False)
        from robodyn.dynamics.forward import forward_motion  # dispatch point

        motion = forward_motion(self.model, vectors["q"], vectors["qd"], vectors["tau"],
                                wrench=applied, friction=self.loads.friction, base=base,
                                contacts=touching)
        result = self._result("forward", [column("qdd", "q̈", motion.qdd,
                                                 self._kinds("qdd"))],
                              vectors, applied, base=base, contacts=touching)
        if motion.base_acceleration is not None:
            result.info["base"] = {"frame": self.model.base_frame, "axes": "world",
                                   "point": "base origin",
                                   "acceleration": [float(v) for v in motion.base_acceleration]}
        if touching:
            result.info["contacts"] = [
                {"frame": c.frame, "kind": c.kind, "force": [float(v) for v in f[:3]],
                 **({"moment": [float(v) for v in f[3:]]} if c.kind == "6d" else {})}
                for c, f in zip(touching, motion.contact_forces, strict=True)]
            if motion.redundant:
                result.notes.append("the contacts are redundant: their forces are the "
                                    "minimum-norm solution of Pinocchio's proximal solver")
            from robodyn.calc.floating import moving_contacts  # dispatch point

            result.warnings += moving_contacts(self.model, vectors, base, touching)
        if self.loads.friction:
            result.notes.append("Coulomb friction uses sign(q̇): none on a joint at rest")
        return _told(_finished(result, self.model), given)

    def gravity(self, q: Value | None = None, *, frame: str | None = None,
                force: Value | None = None, moment: Value | None = None,
                reference: str = "local-world-aligned", base_pose: Value | None = None,
                contacts: list[str] | None = None,
                friction_coefficient: float = FRICTION_COEFFICIENT,
                measured: Value | None = None, state: JointState | None = None,
                srdf: str | None = None, stance: str | None = None) -> Result:
        """Holding torques g(q) of a pose (plus Jᵀ F of a wrench) [N·m] or [N].

        With a payload, also the torques without it and the difference. A floating
        robot standing on contacts: the torques and contact forces that hold it (the
        base wrench is then zero); without contacts, the wrench its base needs. With
        `measured` torques (a resting robot's joint state), those and the residual
        τ_meas − τ.

        Args:
            q: joint positions [rad] or [m] (text, numbers in joint order, or
                {joint: value}); with `srdf`, they override the stance's (named values
                one by one, positional ones all).
            frame, force, moment, reference: a wrench the robot exerts (as `inverse`).
            base_pose, contacts, friction_coefficient: a floating robot (as `inverse`).
            measured: measured torques [N·m] or [N], shown with the residual.
            state: a joint state (a `ros2 topic echo` or JSON file, "-" for stdin, a text
                stream, or what `read_state` returns) giving q instead, and its efforts
                as `measured`; notes say where it came from.
            srdf, stance: an SRDF file and its `<group_state>` (default: the first)
                giving q and a floating base's pose; `q` and `base_pose` override it.

        Raises:
            OptionError: no q (none given, no state, no SRDF), or q given twice (`q`,
                `srdf` or `stance` with `state`), or `stance` without `srdf`.
        """
        friction_coefficient = contact_friction(friction_coefficient)
        given = self.posture(q, ("measured",), state=state, srdf=srdf, stance=stance,
                             base_pose=base_pose)
        q, base_pose = given.q, given.base_pose
        measured = given.measured if measured is None else measured
        vectors = self._state(q)
        applied = self.make_wrench(frame, force, moment, reference)
        base, touching = self._body(base_pose, contacts=contacts)
        zero = np.zeros(len(self.joints))

        def holding(model: RobotModel) -> InverseTerms:
            return inverse_dynamics(model, vectors["q"], zero, zero, wrench=applied,
                                    friction=False, base=base, contacts=touching,
                                    friction_coefficient=friction_coefficient)

        parts = holding(self.model)
        offset = self._offsets() if not touching else 0.0
        tau = parts.tau + offset
        kinds = self._kinds("tau")
        columns = [column("tau", "τ", tau, kinds)]
        if self.loads.payload is not None:
            bare = holding(self.unloaded).tau + offset
            columns = [column("tau", "τ with payload", tau, kinds),
                       column("tau_without_payload", "τ without payload", bare, kinds),
                       column("payload_delta", "Δ payload", tau - bare, kinds)]
        columns += self._limit_columns(tau)
        columns += self._measured(measured, tau)
        result = self._result("gravity", columns, vectors, applied, friction=False, base=base,
                              contacts=touching)
        self._whole_body(result, vectors["q"], base, parts.base_wrench, parts.balance,
                         friction_coefficient)
        if parts.balance is not None and parts.balance.redundant:
            result.notes.append(_INDETERMINATE)
        return _told(_finished(result, self.model), given)

    def _offsets(self) -> np.ndarray:
        """A rotor side file's constant torque offsets per joint [N·m] or [N] (zeros
        without one, or with friction off)."""
        if not self.loads.friction:
            return np.zeros(len(self.joints))
        return self.model.reduce(joint_offsets(self.model))

    def wrench(self, q: Value | None = None, frame: str | None = None,
               force: Value | None = None, moment: Value | None = None,
               reference: str = "local-world-aligned", *,
               state: JointState | None = None, base_pose: Value | None = None,
               contacts: list[str] | None = None,
               friction_coefficient: float = FRICTION_COEFFICIENT,
               srdf: str | None = None, stance: str | None = None) -> Result:
        """Joint torques τ = Jᵀ F [N·m] or [N] that balance a wrench exerted at a frame.

        With a payload, τ also carries the payload's weight (the robot's own weight is
        left out: see `gravity`). `state`: a joint state giving q (as for `gravity`). A
        floating robot: the base takes the rest of Jᵀ F (its wrench, world axes), or the
        `contacts` do (as `gravity`'s base_pose, contacts, friction_coefficient, srdf and
        stance).
        """
        given = self.posture(q, (), state=state, srdf=srdf, stance=stance,
                             base_pose=base_pose)
        vectors = self._state(given.q)
        applied = self.make_wrench(frame, force, moment, reference)
        if applied is None:
            raise InputError("wrench needs a force and/or a moment", "give --force or --moment")
        base, touching = self._body(given.base_pose, contacts=contacts)
        kinds = self._kinds("tau")
        parts = None
        if base is None:
            balance = applied.torques(self.model, vectors["q"])
            carry = np.zeros(len(self.joints))
            if self.loads.payload is not None:
                carry = (gravity_torques(self.model, vectors["q"])
                         - gravity_torques(self.unloaded, vectors["q"]))
            total = balance + carry
        else:
            from robodyn.calc.floating import carried_wrench  # dispatch point: a floating base

            parts = carried_wrench(self.model, self.unloaded if self.loads.payload else None,
                                   vectors["q"], applied, base, touching,
                                   friction_coefficient)
            balance, total = parts.wrench_torque, parts.tau
        columns = [column("tau", "τ = Jᵀ F", total, kinds)]
        if self.loads.payload is not None:
            columns = [column("tau", "τ = Jᵀ F + payload", total, kinds),
                       column("wrench_torque", "Jᵀ F", balance, kinds),
                       column("payload_torque", "payload weight", total - balance, kinds)]
        result = self._result("wrench", columns, vectors, applied, friction=False, base=base,
                              contacts=touching)
        if parts is not None:
            self._whole_body(result, vectors["q"], base, parts.base_wrench, parts.balance,
                             friction_coefficient)
            if parts.balance is not None and parts.balance.redundant:
                result.notes.append(_INDETERMINATE)
        return _told(_finished(result, self.model), given)

    def inverse_trajectory(self, path: str, *, output: str | None = None,
                           inputs: tuple[str, ...] | list[str] = (),
                           on_progress: Callable[[int, int], None] | None = None,
                           topic: str | None = None, time_source: str = "auto",
                           units: str | Mapping[str, str] | None = None,
                           smooth: str | float | None = "auto", series: int = 0,
                           contacts: list[str] | None = None,
                           friction_coefficient: float = FRICTION_COEFFICIENT,
                           hold: Value | None = None,
                           lock: Mapping[str, Value | None] | None = None) -> Result:
        """τ(t) of every sample of a run, its per-joint summary, and (when the run has
        measured torques) the model against them.

        Args:
            path: a CSV or Parquet file of t, q_<joint> [, qd_, qdd_, tau_<joint>]
                (header units allowed: "q_elbow [deg]"); a rosbag2 folder, .mcap, .db3
                or ROS 1 .bag of sensor_msgs/JointState; a .yaml/.json file of joint
                states (`ros2 topic echo` output) or "-" for them on stdin.
            output: where τ(t) goes: a .csv or .parquet file, "-" for CSV on stdout, or
                None for nowhere (the summary only).
            inputs: files that `output` must not replace (the URDF is added).
            on_progress: called with (rows done, rows in all) after each chunk.
            topic: a bag's JointState topic (default: its only one).
            time_source: "auto" (header stamps, or receive times when all are 0),
                "header" or "receive".
            units: units of values without one ("deg", "deg, ms", or {"angle": "deg"}).
            smooth: "auto" (chosen from the run's first rows, whatever its source:
                numpy.gradient where they are noise-free, else the Savitzky–Golay
                window of least estimated q̈ error; `runs.window_choice`), "off"
                (numpy.gradient), or a window ("50 ms", or [s]).
            series: also keep τ(t), q̇(t) and power for plots, decimated to about this
                many points (each the min and max of its rows, so peaks survive; exact
                for runs this short): `result.series`, a `dynamics.series.Series`.
                0 keeps none, unless the run has measured torques: then about 1000
                points, with "tau_measured" beside "tau".
            contacts: a floating robot's contacts ("FRAME", "FRAME:point", "FRAME:6d")
                carrying it through the whole run; each row is balanced as `inverse`
                balances one state, and the forces go to `output` as f_<frame>_x|y|z.
                Without contacts a floating robot's base wrench (what the environment
                must apply to the base, world axes) goes there as base_fx … base_mz. A
                table gives the base's pose as base_x, base_y, base_z and base_roll,
                base_pitch, base_yaw or base_qx … base_qw (else it is held at the origin).
            friction_coefficient: μ the contacts' friction ratios are judged against.
            hold: where joints the run lacks are held still (q̇ = q̈ = 0), like `q` of
                `inverse` (text, numbers in joint order, {name: value}); a joint it does
                not name is held at 0, or at the limit nearest 0 when 0 is outside its
                limits. `info["held"]` and a note say which joints were held, and where.
            lock: joints held still whether or not the run has them, {name: value, or
                None for its `hold` value}, or their names alone (["elbow"]).

        Returns:
            The summary: peak and RMS τ, peak speed and power against the URDF limits
            (warnings say which were exceeded); with measured torques, the groups
            "comparison" (residual_rms, residual_peak, explained) and "friction_fit",
            and `series` with τ_meas beside τ_model for plots.
        """
        from robodyn.calc.trajectories import inverse_over_run  # dispatch point: a run

        friction_coefficient = contact_friction(friction_coefficient)
        return inverse_over_run(self, path_text(path), output=path_text(output),
                                inputs=[path_text(i) for i in inputs],
                                on_progress=on_progress, topic=topic,
                                time_source=time_source, units=units, smooth=smooth,
                                series=series, contacts=contacts,
                                friction_coefficient=friction_coefficient, hold=hold,
                                lock=lock)

    def simulate(self, q0: Value | None = None, qd0: Value | None = None, *,
                 duration: Value | None = None, dt: Value = 1e-3, controller: str = "none",
                 target: Value | None = None, kp: Value | None = None,
                 kd: Value | None = None,
                 reference: str | Mapping[str, npt.ArrayLike] | None = None,
                 integrator: str = "rk4", saturate: bool = False, frame: str | None = None,
                 force: Value | None = None, moment: Value | None = None,
                 wrench_reference: str = "local-world-aligned", output: str | None = None,
                 inputs: tuple[str, ...] | list[str] = (),
                 on_progress: Callable[[int, int], None] | None = None,
                 base_pose: Value | None = None, base_twist: Value | None = None,
                 contacts: list[str] | None = None,
                 friction_coefficient: float = FRICTION_COEFFICIENT,
                 srdf: str | None = None, stance: str | None = None) -> Result:
        """Integrate the equation of motion under a controller, from (q0, q̇0).

        Args:
            q0, qd0: the start state [rad] or [m], [rad/s] or [m/s] (qd0 default 0;
                with a reference, both default to its first row).
            duration: how long [s] (default: the reference's span); dt: the step [s].
            controller: "none", "gravity", "pd-gravity" or "computed-torque".
            target: the set point [rad] or [m] of pd-gravity or computed-torque; or
            reference: a trajectory file (t, q_<joint> [, qd_, qdd_]) or a map of
                arrays {"t", "q", "qd", "qdd"} to track.
            kp, kd: gains, one for all or one per joint: pd-gravity [N·m/rad],
                [N·m·s/rad] ([N/m], [N·s/m]); computed-torque [1/s²], [1/s]. kd
                defaults to critical damping of the linearised loop.
            integrator: "rk4", "semi-implicit" (MuJoCo's Euler) or "euler".
            saturate: clip τ to the URDF effort limits (each clip is counted).
            frame, force, moment, wrench_reference: a constant wrench the robot exerts
                at a frame during the run (force [N], moment [N·m]).
            output: where the run goes: .csv or .parquet, "-" for CSV on stdout, or None.
            inputs: files `output` must not replace (the URDF and reference are added).
            on_progress: called with (steps done, steps in all) as the run advances.
            base_pose, base_twist: a floating base's start pose ("x y z roll pitch yaw"
                or x y z qx qy qz qw) and velocity (world axes [m/s, rad/s], default 0).
            contacts: frames of a floating robot held where they are at t = 0
                ("FRAME", "FRAME:point" or "FRAME:6d"); q̈ is then Pinocchio's
                constrained dynamics, and the contact forces are summarised.
            friction_coefficient: μ the contacts' friction ratios are judged against.
            srdf, stance: an SRDF and its `<group_state>` (default: the first) to start
                at (q0 and a floating base's pose; `q0` and `base_pose` override it).

        Returns:
            The summary (final and largest error, settling time to 2 %, peak τ against
            the limits, energy; a floating base's motion and the contact forces);
            `result.run` holds the time series for plots.

        Raises:
            InputError: bad values; ModelError: a singular model or a diverging run.
        """
        from robodyn.calc.simulation import Body, run_simulation  # dispatch point

        friction_coefficient = contact_friction(friction_coefficient)
        given = Posture(q=q0, base_pose=base_pose)
        if srdf is not None or stance is not None:
            given = self.posture(q0, srdf=srdf, stance=stance, flag="--q0",
                                 base_pose=base_pose)
        q0, base_pose = given.q, given.base_pose
        applied = self.make_wrench(frame, force, moment, wrench_reference)
        return _told(run_simulation(self, q0, qd0, duration=duration, dt=dt, controller=controller,
                              target=target, kp=kp, kd=kd, reference=path_text(reference),
                              integrator=integrator, saturate=saturate, wrench=applied,
                              output=path_text(output),
                              inputs=[path_text(i) for i in inputs], on_progress=on_progress,
                              body=Body(base_pose, base_twist, contacts,
                                        friction_coefficient)), given)

    def excite(self, *, duration: Value = 10.0, harmonics: int = 5,
               base_frequency: Value | None = None, rate: Value = 100.0, seed: int = 0,
               margin: Value = 0.1, acceleration_limit: Value | None = None,
               output: str | None = None, inputs: tuple[str, ...] | list[str] = (),
               max_seconds: Value = 120.0) -> Result:
        """An excitation trajectory for identification (see `calc.excite.excite`)."""
        from robodyn.calc.excite import excite  # dispatch point: identification

        return excite(self, duration=duration, harmonics=harmonics,
                      base_frequency=base_frequency, rate=rate, seed=seed, margin=margin,
                      acceleration_limit=acceleration_limit, output=path_text(output),
                      inputs=[path_text(i) for i in inputs],
                      max_seconds=max_seconds)

    def joint_table(self) -> Result:
        """The joints every vector follows, in order: type, limits, frames (and which
        joints follow which)."""
        return joint_listing.joint_table(self)

    def posture(self, q: Value | None, uses: tuple[str, ...] = (), *,
                state: JointState | None = None,
                srdf: str | None = None, stance: str | None = None, flag: str = "--q",
                qd: Value | None = None, qdd: Value | None = None, tau: Value | None = None,
                base_pose: Value | None = None) -> Posture:
        """The state a calculation runs at: `q` (and `base_pose`) over an SRDF stance,
        or a joint state merged with the values given (`calc.posture.joint_state`;
        `uses` says what the state's velocities and efforts serve as).

        Raises:
            OptionError: no q, q given twice, a stance without an SRDF.
        """
        state, srdf = path_text(state), path_text(srdf)
        if state is None and srdf is None and stance is None and q is not None:
            return Posture(q=q, qd=qd, qdd=qdd, tau=tau, base_pose=base_pose)
        return joint_state(self, state, uses, q=q, srdf=srdf, stance=stance, flag=flag,
                           qd=qd, qdd=qdd, tau=tau, base_pose=base_pose)

    # ---------------------------------------------------------------- helpers

    def _state(self, q: Value | None, **others: Value | None) -> dict[str, np.ndarray]:
        """SI vectors of the state given (q and others), each checked."""
        state = {"q": self.values(q, "q", "--q")}
        for name, value in others.items():
            state[name] = self.values(value, name, f"--{name}")
        self._positional = any(
            value is not None and not isinstance(value, Mapping)
            and not (isinstance(value, str) and "=" in value)
            for value in (q, *others.values()))
        return state

    @cached_property
    def order_differs(self) -> bool:
        """Whether Pinocchio orders the joints otherwise than the URDF file does."""
        return [j.idx_v for j in self.model.joints] != sorted(j.idx_v for j in self.model.joints)

    def _limit_columns(self, tau: np.ndarray) -> list:
        """Columns of each joint's URDF effort limit [N·m] or [N] and |τ|/limit (how much
        of it holding takes), NaN (null in JSON) where the URDF gives no limit."""
        limits = np.array([np.nan if j.effort is None or j.effort <= 0 else j.effort
                           for j in self.model.joints])
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            ratio = np.abs(tau) / limits  # inf beside a subnormal limit (1e-320)
        return [column("effort_limit", "limit", limits, self._kinds("tau"), given=True),
                column("effort_ratio", "τ/limit", ratio, [units.NUMBER] * len(limits))]

    def _measured(self, measured: Value | None, tau: np.ndarray) -> list:
        """Columns τ_meas and τ_meas − τ, or none without a measurement."""
        if measured is None:
            return []
        # a joint a name=value measurement leaves out was not measured: no residual
        values = self.values(measured, "tau", "measured effort", missing=np.nan)
        kinds = self._kinds("tau")
        return [column("tau_measured", "τ_meas", values, kinds),
                column("residual", "τ_meas − τ", values - tau, kinds)]

    def _body(self, pose: Value | None = None, twist: Value | None = None,
              acceleration: Value | None = None, contacts: list[str] | None = None, *,
              refuse_fixed: bool = True) -> tuple[BaseState | None, list[Contact]]:
        """A floating base's state and the contacts (`calc.floating.floating_inputs`);
        None and none for a fixed base given neither."""
        if (not self.model.floating and not contacts
                and pose is None and twist is None and acceleration is None):
            return None, []
        # dispatch point: a floating base and contacts
        from robodyn.calc.floating import floating_inputs

        return floating_inputs(self.model, pose, twist, acceleration, contacts,
                               refuse_fixed=refuse_fixed)

    def _kinds(self, quantity: str) -> list[units.Kind]:
        return [JOINT_QUANTITY_KINDS[quantity][int(p)] for p in self.model.prismatic]

    def _whole_body(self, result: Result, positions: np.ndarray, base: BaseState | None,
                    base_wrench: np.ndarray | None, balance: Balance | None,
                    friction_coefficient: float,
                    motion: list[ContactMotion] | None = None) -> None:
        """A floating robot's base wrench, contacts (and how the state moves them), total
        mass and CoM into a result."""
        if not self.model.floating:
            return
        from robodyn.calc.floating import describe  # dispatch point: a floating base

        q = self.model.configuration(positions, None if base is None else base.pose)
        result.warnings += describe(self.model, result.info, q, base_wrench, balance,
                                    friction_coefficient, motion)

    def _result(self, command: str, columns: list, state: dict[str, np.ndarray],
                applied: Wrench | None, friction: bool = True, base: BaseState | None = None,
                contacts: list[Contact] | None = None) -> Result:
        """A result with the inputs it was computed for and its warnings."""
        result = Result(command, self.name, self.joints, columns,
                        inputs=self.inputs(state, applied, friction))
        if self.model.floating:
            assert base is not None
            result.inputs["base"] = {"type": "floating", "frame": self.model.base_frame,
                                     "pose": [float(v) for v in base.pose],
                                     "twist": [float(v) for v in base.twist],
                                     "acceleration": [float(v) for v in base.acceleration]}
        if contacts:
            result.inputs["contacts"] = [c.text for c in contacts]
        if applied is not None:
            result.info["wrench"] = {"frame": applied.frame, "reference": applied.reference,
                                     "convention": WRENCH_CONVENTION}
        result.warnings += outside_limits(self.model, state["q"])
        if self._positional and self.order_differs:
            result.notes.append("positional values are in the URDF file's joint order, not "
                                "Pinocchio's (robodyn joints lists it)")
        return result

    def inputs(self, state: dict[str, np.ndarray] | None = None,
               applied: Wrench | None = None, friction: bool = True) -> dict[str, object]:
        """The record of what a result was computed for (JSON-ready, SI units)."""
        record: dict[str, object] = {"robot": self.source}
        for name, values in (state or {}).items():
            record[name] = [float(v) for v in values]
        if state:
            record["units"] = {name: [k.si for k in self._kinds(name)] for name in state}
        record["gravity"] = [float(v) for v in self.loads.gravity]
        payload = self.loads.payload
        record["payload"] = None if payload is None else {
            "mass": payload.mass, "frame": self.model.payload_frame,
            "com": list(payload.com), "inertia": [list(row) for row in payload.inertia]}
        record["rotors"] = self.loads.rotors
        if friction:
            record["friction"] = self.loads.friction
            if self.loads.friction and self.loads.joint_friction:
                record["friction_from_rotors"] = list(self.loads.joint_friction)
        if applied is not None:
            record["wrench"] = {"frame": applied.frame, "reference": applied.reference,
                                "force": [float(v) for v in applied.force],
                                "moment": [float(v) for v in applied.moment]}
        record["versions"] = {"robodyn": __version__, "pinocchio": pin.__version__}
        return record


def contact_friction(value: float | str) -> float:
    """μ the contacts are judged against, as given (a number or a text), checked as the
    command line's --friction-coefficient is: finite and ≥ 0.

    Raises:
        InputError: not a number, not finite, or negative.
    """
    mu = as_scalar(value, units.NUMBER, "--friction-coefficient")
    if mu < 0:
        raise InputError(f"--friction-coefficient: {mu:g} is negative",
                         "a friction coefficient is 0 or more")
    return mu


def _told(result: Result, given: Posture) -> Result:
    """The result with the notes and warnings of where its state came from."""
    result.notes += given.notes
    result.warnings[:0] = given.warnings
    return result


def _finished(result: Result, model: RobotModel) -> Result:
    """The result, unless a value is not finite (then a model error: never print NaN);
    torques beyond a joint's URDF effort limit are warnings."""
    for col in result.columns:
        if col.key in UNLIMITED:
            continue
        values = col.values[~np.isnan(col.values)] if col.key in UNMEASURED else col.values
        if col.text is None and not np.isfinite(values).all():
            raise ModelError(f"{model.description.path}: {col.key} is not finite: the inputs "
                             "or the model's numbers overflow")
    if result.command in ("inverse", "gravity", "wrench"):
        tau = result.columns[0].values
        for value, joint in zip(tau, model.joints, strict=True):
            if joint.effort is not None and joint.effort > 0 and abs(value) > joint.effort:
                unit = "N" if joint.prismatic else "N·m"
                limit = format_number(joint.effort)
                result.warnings.append(f"joint '{joint.name}' needs |τ| = {abs(value):.4g} "
                                       f"{unit}, above its effort limit {limit} {unit}")
    return result

