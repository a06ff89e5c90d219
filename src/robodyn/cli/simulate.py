"""The simulate command: the equation of motion integrated under a controller."""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

import click

from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    OutputOptions,
    SourceOptions,
    StanceOptions,
    WrenchOptions,
)
from robodyn.cli import cli
from robodyn.cli.calculate import inputs_of, load_robot, posture, told
from robodyn.cli.completion import complete_joint_values
from robodyn.cli.options import (
    CALCULATION_FORMATS,
    FILE,
    FILE_OR_DASH,
    body_options,
    load_options,
    output_record,
    robot_argument,
    wrench_options,
)
from robodyn.cli.output import check_summary, emit, resolve_format, warn
from robodyn.cli.progress import progress_bar
from robodyn.render import calculation_renderer

if TYPE_CHECKING:
    from robodyn.results import Result
    from robodyn.values.coerce import Value

# The library's choices (dynamics.simulation.controllers.CONTROLLERS,
# dynamics.simulation.integrators.INTEGRATORS),
# spelled out so that the command's options load no simulation code; a test keeps them
# equal.
CONTROLLER_CHOICES = ("none", "gravity", "pd-gravity", "computed-torque")
INTEGRATOR_CHOICES = ("rk4", "semi-implicit", "euler")


@cli.command()
@robot_argument()
@click.option("--q0", metavar="VECTOR", shell_complete=complete_joint_values,
              help="Start positions [rad|m], one per joint or name=value (default with "
                   "--reference: its first row).")
@click.option("--qd0", metavar="VECTOR", shell_complete=complete_joint_values,
              help="Start velocities [rad/s|m/s] (default 0).")
@click.option("--duration", metavar="T",
              help="Simulated time, e.g. 2s or 2 (default: the reference's span).")
@click.option("--dt", metavar="DT", default="1 ms", show_default=True,
              help="Integration step, e.g. 1ms or 0.001.")
@click.option("--controller", type=click.Choice(CONTROLLER_CHOICES), default="none",
              show_default=True,
              help="none: τ = 0; gravity: τ = g(q); pd-gravity: Kp e + Kd ė + g(q); "
                   "computed-torque: M(q)(q̈_d + Kd ė + Kp e) + C q̇ + g + τ_f.")
@click.option("--target", metavar="VECTOR", shell_complete=complete_joint_values,
              help="Set point [rad|m] of pd-gravity or computed-torque.")
@click.option("--reference", type=FILE, metavar="TRAJECTORY",
              help="CSV or Parquet of t, q_<joint> [, qd_, qdd_] to track (pd-gravity, "
                   "computed-torque).")
@click.option("--kp", metavar="GAINS", shell_complete=complete_joint_values,
              help="Proportional gain, one for all or one per joint: pd-gravity [N·m/rad], "
                   "computed-torque [1/s²].")
@click.option("--kd", metavar="GAINS", shell_complete=complete_joint_values,
              help="Derivative gain: pd-gravity [N·m·s/rad], computed-torque [1/s] "
                   "(default: critical damping).")
@click.option("--integrator", type=click.Choice(INTEGRATOR_CHOICES), default="rk4",
              show_default=True,
              help="rk4; semi-implicit (q̇ then q, MuJoCo's Euler); euler (explicit).")
@click.option("--saturate", is_flag=True,
              help="Clip τ to the URDF effort limits; each clipped row is counted.")
@load_options
@wrench_options(frame_required=False, reference="--wrench-reference")
@body_options(twist=True, q="--q0")
@click.option("--output", "-o", type=FILE_OR_DASH,
              metavar="RUN", help="Write the run (t, q_, qd_, qdd_, tau_, energies) to RUN: "
                                  ".csv or .parquet; - is CSV on stdout.")
@click.option("--summary", type=FILE_OR_DASH, metavar="FILE",
              help="Write the summary to FILE (format from its suffix) instead of stdout.")
@click.option("--format", "fmt", type=click.Choice(CALCULATION_FORMATS),
              help="Format of the summary (default: from --summary's suffix, else table).")
@click.option("--fail-on-limits", is_flag=True,
              help="Exit 1 when τ, q̇ or q exceeds a URDF limit during the run.")
@output_record
def simulate(robot: str, sources: SourceOptions, q0: str | None, qd0: str | None,
             duration: str | None, dt: str, controller: str, target: str | None,
             reference: str | None, kp: str | None, kd: str | None, integrator: str,
             saturate: bool, load: LoadOptions, wrench: WrenchOptions, base: BaseOptions,
             contacts: ContactOptions, stance: StanceOptions, output: OutputOptions,
             fail_on_limits: bool) -> None:
    """Integrate the equation of motion under a controller and summarise the run.

    The controllers use the robot as loaded (payload, rotors, friction, the wrench at
    --frame): gravity holds any start pose, pd-gravity goes to --target, computed-torque
    tracks --reference exactly. The summary gives the final and largest error, the
    settling time to 2 % of the initial error, peak τ against the effort limits and the
    energy; the run goes to --output, readable by `inverse --trajectory`.

    --srdf/--stance start it at an SRDF <group_state> (as gravity's q; --q0 and
    --base-pose override it). With --base floating the base is free (start at
    --base-pose, --base-twist); each --contact frame is held where it is at t = 0 (q̈
    from Pinocchio's constrained dynamics). gravity then holds the standing torques of
    `gravity --base floating --contact …`; the summary adds the base's motion and, per
    contact, the peak and least normal force, whether it pulled and the peak friction
    ratio against μ; the run adds base_x … base_qw and f_<frame>_x/_y/_z.

    \b
    Examples:
      robodyn simulate pendulum --q0 "90 deg" --duration 2s --dt 1ms -o fall.csv
      robodyn simulate two_link_arm --q0 "0 0" --controller pd-gravity \\
          --target "45 deg, -30 deg" --kp 200 --duration 3s
      robodyn simulate quadruped --base floating --base-pose "0 0 0.35 0 0 0" \\
          --q0 "0.6 -1.2 0.6 -1.2 0.6 -1.2 0.6 -1.2" --controller gravity --duration 0.2s \\
          --contact FL_foot --contact FR_foot --contact HL_foot --contact HR_foot
    """
    loaded = load_robot(robot, sources, load, base)
    start: Value | None = q0
    pose: Value | None = base.base_pose
    given = None
    if stance.srdf or stance.stance:  # q0 (and the base pose) from the stance
        given = posture(loaded, q0, base, stance, "--q0")
        start, pose = given.q, given.base_pose
    files = inputs_of(robot, load.rotors, stance.srdf, reference, loaded=loaded)
    check_summary(output, files, CALCULATION_FORMATS)
    with progress_bar("simulate") as bar:
        summary = loaded.simulate(
            start, qd0, duration=duration, dt=dt, controller=controller, target=target,
            kp=kp, kd=kd, reference=reference, integrator=integrator, saturate=saturate,
            frame=wrench.frame, force=wrench.force, moment=wrench.moment,
            wrench_reference=wrench.reference, output=output.output, inputs=files,
            on_progress=bar, base_pose=pose, base_twist=base.base_twist,
            contacts=list(contacts.contacts) or None, friction_coefficient=contacts.mu)
    _report(summary if given is None else told(summary, given), output, files, fail_on_limits)


def _report(summary: Result, output: OutputOptions, files: list[str],
            fail_on_limits: bool) -> None:
    """Warnings to stderr; the summary to stdout, --summary, or stderr when stdout
    carries the run."""
    target = output.summary
    fmt = resolve_format(output.fmt, target, CALCULATION_FORMATS, "table", "--summary")
    for message in summary.warnings:
        warn(message)
    text = calculation_renderer(fmt, target)(summary)
    if target is None and output.output == "-":
        click.echo(text, nl=False, err=True)
    else:
        emit(text, target, files)
    if fail_on_limits and summary.info.get("limits_exceeded"):
        sys.exit(1)
