"""The calculations of motion: inverse (τ of a state or of a whole run) and forward (q̈)."""

from __future__ import annotations

from typing import Any

import click

from robodyn.cli import cli
from robodyn.cli.calculate import (
    body_arguments,
    joint_state,
    load_robot,
    render,
    require,
    wrench_arguments,
)
from robodyn.cli.options import (
    FILE_OR_DASH,
    body_options,
    command_options,
    load_options,
    lock_option,
    output_options,
    robot_argument,
    state_option,
    state_options,
    trajectory_options,
    wrench_options,
)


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
@command_options
def inverse(options: dict[str, Any]) -> None:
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
    from robodyn.cli.trajectory import inverse_trajectory, refuse_trajectory_options

    if options["trajectory"]:
        return inverse_trajectory(options)
    refuse_trajectory_options(options)
    robot = load_robot(options)
    values = joint_state(options, robot, ("qd", "qdd", "measured"))
    result = robot.inverse(values["q"], values["qd"], values["qdd"],
                           **wrench_arguments(options), terms=options["terms"],
                           matrices=options["matrices"], measured=values.get("measured"),
                           **{**body_arguments(options, "base_twist", "base_acc", "contacts",
                                      "friction_coefficient"),
                              "base_pose": values["base_pose"]})
    result.notes += values.get("notes", [])
    render(result, options)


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
@command_options
def forward(options: dict[str, Any]) -> None:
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
    if options["robot"] is None:
        if options["state"]:
            raise click.UsageError("--state needs ROBOT")
        return _forward_by_hand(options)
    if options["mass_matrix"] or options["bias"] or options["gravity_torque"] or options[
            "external_torque"]:
        raise click.UsageError("--mass-matrix, --bias, --gravity-torque and --external-torque "
                               "are for use without ROBOT")
    robot = load_robot(options)
    values = joint_state(options, robot, ("qd", "tau"))
    require(values, "tau")
    result = robot.forward(values["q"], values["qd"], values["tau"],
                           **wrench_arguments(options),
                           **{**body_arguments(options, "base_twist", "contacts"),
                              "base_pose": values["base_pose"]})
    result.notes += values.get("notes", [])
    render(result, options)


def _forward_by_hand(options: dict[str, Any]) -> None:
    """forward without ROBOT: the hand calculation."""
    from robodyn.api import forward_by_hand
    from robodyn.values.vectors import parse_matrix

    needed = ["mass_matrix", "bias", "gravity_torque", "tau"]
    missing = [f"--{n.replace('_', '-')}" for n in needed if options[n] is None]
    if missing:
        raise click.UsageError(f"give ROBOT, or {', '.join(missing)} for a hand calculation")
    result = forward_by_hand(parse_matrix(options["mass_matrix"], "--mass-matrix"),
                             options["bias"], options["gravity_torque"], options["tau"],
                             options["external_torque"])
    render(result, options)
