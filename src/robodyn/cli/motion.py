"""The calculations of motion: inverse (τ of a state or of a whole run) and forward (q̈)."""

from __future__ import annotations

from collections.abc import Callable

import click

from robodyn.api import forward_by_hand
from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    OutputOptions,
    SourceOptions,
    StanceOptions,
    StateOptions,
    WrenchOptions,
)
from robodyn.calc.run_options import RunReadingOptions
from robodyn.cli import cli
from robodyn.cli.calculate import inputs_of, joint_state, load_robot, render, told
from robodyn.cli.options import (
    FILE_OR_DASH,
    PATH_OR_DASH,
    TIME_SOURCE,
    TOPIC,
    body_options,
    gather,
    load_options,
    lock_option,
    output_options,
    robot_argument,
    state_option,
    state_options,
    wrench_options,
)
from robodyn.cli.trajectory import Trajectory, inverse_trajectory, refuse_trajectory_options
from robodyn.values.vectors import parse_matrix


def trajectory_options(function: Callable) -> Callable:
    """--trajectory RUN and how to read it: topic, time source, units, smoothing: `run`
    (RunReadingOptions)."""
    function = gather("run", RunReadingOptions, ("trajectory", "topic", "time_source",
                                                 "trajectory_units", "smooth"))(function)
    for option in reversed([
        click.option("--trajectory", type=PATH_OR_DASH, metavar="RUN",
                     help="A run: CSV or Parquet of t, q_<joint> [, qd_, qdd_, tau_<joint>]; "
                          "a rosbag2 folder, .mcap, .db3 or ROS 1 .bag; a .yaml/.json of "
                          "joint states, or - for them on stdin."),
        TOPIC,
        TIME_SOURCE,
        click.option("--trajectory-units", metavar="UNITS",
                     help="Units of values whose header has none, e.g. \"deg\" or \"deg, "
                          "ms\" (q_ in deg, qd_ in deg/s, qdd_ in deg/s², t in ms)."),
        click.option("--smooth", metavar="auto|off|WINDOW",
                     help="Derive q̇, q̈ by Savitzky–Golay fits (order 4) over WINDOW "
                          "(\"50 ms\"), or off (numpy.gradient). Default auto: chosen "
                          "from the data (numpy.gradient if noise-free, else the window "
                          "of least estimated q̈ error); the output says which."),
    ]):
        function = option(function)
    return function


@cli.command()
@robot_argument()
@state_options("q", "qd", "qdd")
@state_option
@load_options
@wrench_options(frame_required=False)
@click.option("--terms", is_flag=True, help="Show each term: M q̈, C q̇, g, Jᵀ F_ext, τ_f.")
@click.option("--matrices", is_flag=True, help="Also print M(q) and C(q, q̇).")
@trajectory_options
@lock_option("With --trajectory: hold JOINT still at VALUE for the whole run (default: its "
             "--q value, else 0 within its limits), e.g. --lock \"panda_finger_joint1=20 mm\"."
             " Joints the run lacks are held so without it.", metavar="JOINT[=VALUE]")
@click.option("--summary", type=FILE_OR_DASH, metavar="FILE",
              help="With --trajectory: write the summary to FILE (format from its suffix).")
@click.option("--fail-on-limits", is_flag=True,
              help="With --trajectory: exit 1 when a torque or speed exceeds its URDF limit.")
@body_options(twist=True, acceleration=True)
@output_options
def inverse(robot: str, sources: SourceOptions, state: StateOptions, load: LoadOptions,
            wrench: WrenchOptions, terms: bool, matrices: bool, run: RunReadingOptions,
            lock: tuple[str, ...], fail_on_limits: bool, base: BaseOptions,
            contacts: ContactOptions, stance: StanceOptions, output: OutputOptions) -> None:
    """Joint torques τ that a state (q, q̇, q̈) requires: inverse dynamics.

    With --state, q and q̇ come from a joint state (`ros2 topic echo` output; - is
    stdin) and its effort is shown beside τ with the residual.

    With --trajectory, τ(t) for every sample of a run (a CSV or Parquet table, a ROS
    bag, or joint states), written to --output (CSV or Parquet by its suffix; `-o -`
    is CSV on stdout), and a per-joint summary of peak and RMS torque, speed and power
    against the URDF limits, on stdout (or --summary FILE). When the run has measured
    torques (bag efforts, tau_<joint> columns), the summary compares the model with
    them: residual RMS and peak, the share explained, and a viscous + Coulomb friction
    fit with standard errors. Joints the run lacks (a log without the gripper) are
    held still at their --q value (else 0, moved into their limits), and the summary
    says so; --lock JOINT=VALUE holds a joint the run has.

    \b
    Examples:
      robodyn inverse ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --qdd "1 1 1 0 0 0" --terms
      robodyn inverse two_link_arm --q "shoulder=30 deg" --payload "1 kg"
      echo '{"position": {"pivot": "30 deg"}, "effort": {"pivot": 2.5}}' \\
          | robodyn inverse pendulum --state -
    """
    if run.trajectory:
        return inverse_trajectory(Trajectory(robot, sources, state, load, wrench, terms,
                                             matrices, run, lock, fail_on_limits, base,
                                             contacts, stance, output))
    refuse_trajectory_options(run, lock, fail_on_limits, output)
    loaded = load_robot(robot, sources, load, base)
    given = joint_state(loaded, state, ("qd", "qdd", "measured"), base, stance)
    result = loaded.inverse(given.q, given.qd, given.qdd, frame=wrench.frame,
                            force=wrench.force, moment=wrench.moment,
                            reference=wrench.reference, terms=terms, matrices=matrices,
                            measured=given.measured, base_pose=given.base_pose,
                            base_twist=base.base_twist, base_acc=base.base_acc,
                            contacts=list(contacts.contacts) or None,
                            friction_coefficient=contacts.mu)
    render(told(result, given), output, inputs_of(robot, load.rotors, state.state,
                                                  stance.srdf, loaded=loaded))


@cli.command()
@robot_argument(required=False)
@state_options("q", "qd", "tau")
@state_option
@load_options
@wrench_options(frame_required=False)
@click.option("--mass-matrix", metavar="\"M11 M12; M21 M22\"",
              help="Hand calculation without a URDF: M, rows separated by ';'.")
@click.option("--bias", metavar="VECTOR", help="With --mass-matrix: c = C(q, q̇) q̇.")
@click.option("--gravity-torque", metavar="VECTOR", help="With --mass-matrix: g(q).")
@click.option("--external-torque", metavar="VECTOR",
              help="With --mass-matrix: τ_ext = Jᵀ F_ext (default 0).")
@body_options(twist=True)
@output_options
def forward(robot: str | None, sources: SourceOptions, state: StateOptions,
            load: LoadOptions, wrench: WrenchOptions, mass_matrix: str | None,
            bias: str | None, gravity_torque: str | None, external_torque: str | None,
            base: BaseOptions, contacts: ContactOptions, stance: StanceOptions,
            output: OutputOptions) -> None:
    """Joint accelerations q̈ that torques τ produce at (q, q̇): forward dynamics.

    Without ROBOT, solves M q̈ = τ − c − g − τ_ext for numbers given by hand.

    With --state, q, q̇ and τ come from a joint state (position, velocity, effort).

    \b
    Examples:
      robodyn forward ir6 --q "0, -90 deg, 90 deg, 0, 0, 0" --tau "0 10 5 0 0 0"
      robodyn forward --mass-matrix "4 1; 1 2" --bias "0.5 -0.2" \\
          --gravity-torque "12 3" --tau "30 10"
      echo '{"pivot": "30 deg"}' | robodyn forward pendulum --state - --tau 1
    """
    if robot is None:
        if state.state:
            raise click.UsageError("--state needs ROBOT")
        return _forward_by_hand(mass_matrix, bias, gravity_torque, state.tau,
                                external_torque, output, inputs_of(None, load.rotors))
    if mass_matrix or bias or gravity_torque or external_torque:
        raise click.UsageError("--mass-matrix, --bias, --gravity-torque and --external-torque "
                               "are for use without ROBOT")
    loaded = load_robot(robot, sources, load, base)
    given = joint_state(loaded, state, ("qd", "tau"), base, stance)
    if given.tau is None and loaded.joints:
        raise click.UsageError("--tau is required")
    result = loaded.forward(given.q, given.qd, given.tau, frame=wrench.frame,
                            force=wrench.force, moment=wrench.moment,
                            reference=wrench.reference, base_pose=given.base_pose,
                            base_twist=base.base_twist,
                            contacts=list(contacts.contacts) or None)
    render(told(result, given), output, inputs_of(robot, load.rotors, state.state,
                                                  stance.srdf, loaded=loaded))


def _forward_by_hand(mass_matrix: str | None, bias: str | None, gravity_torque: str | None,
                     tau: str | None, external_torque: str | None,
                     output: OutputOptions, inputs: list[str]) -> None:
    """forward without ROBOT: the hand calculation."""
    given = {"--mass-matrix": mass_matrix, "--bias": bias,
             "--gravity-torque": gravity_torque, "--tau": tau}
    missing = [flag for flag, value in given.items() if value is None]
    if missing:
        raise click.UsageError(f"give ROBOT, or {', '.join(missing)} for a hand calculation")
    assert mass_matrix is not None and bias is not None and gravity_torque is not None
    assert tau is not None
    result = forward_by_hand(parse_matrix(mass_matrix, "--mass-matrix"), bias,
                             gravity_torque, tau, external_torque)
    render(result, output, inputs)
