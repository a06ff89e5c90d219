"""`robodyn report`: one robot's diagnostics as an HTML or Markdown report, with plots."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from robodyn.calc.check_settings import CheckSettings
from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    SourceOptions,
    StanceOptions,
)
from robodyn.cli import cli
from robodyn.cli.calculate import inputs_of
from robodyn.cli.options import FILE, TIME_SOURCE, TOPIC, load_options, robot_argument
from robodyn.cli.output import SUFFIXES, resolve_format
from robodyn.cli.progress import progress_bar
from robodyn.cli.settings import (
    FAIL_ON,
    check_settings,
    check_settings_options,
    command_line,
    stance_options,
)
from robodyn.errors import MAX_LINE, one_line
from robodyn.reports.robot_report import report as make_report
from robodyn.reports.verdict import HEADLINES, tally


@cli.command()
@robot_argument()
@click.option("--output", "-o", required=True, type=FILE,
              metavar="FILE.html|FILE.md",
              help="The report: .html (one self-contained page) or .md (plots as SVG files "
                   "in FILE-plots/ beside it).")
@click.option("--trajectory", type=click.Path(), metavar="RUN",
              help="Also plot τ(t), q̇(t) and power of this trajectory (CSV, Parquet or "
                   "a bag) against the limits; with measured torques (tau_<joint>, "
                   "JointState effort), τ_meas against the model; for a simulate run, "
                   "q(t) against its target (qref_<joint>).")
@TOPIC
@TIME_SOURCE
@load_options
@stance_options
@check_settings_options
@click.option("--fail-on", type=click.Choice(FAIL_ON),
              help="Exit 1 when a finding is at or above this (default never).")
@click.option("--timestamp", is_flag=True,
              help="Record when the report was made (off: the same inputs give the same "
                   "bytes).")
def report(robot: str, sources: SourceOptions, output: str, trajectory: str | None,
           topic: str | None, time_source: str | None, load: LoadOptions, base: BaseOptions,
           contacts: ContactOptions,
           stance: StanceOptions, settings: CheckSettings, timestamp: bool) -> None:
    """Write a report of one robot a design review can read: the verdict, the findings,
    the model's links and joints, every diagnostic with its measured numbers, and plots
    (energy drift, holding torques against the effort limits, payload capacity, the
    spectrum of M; with --trajectory, τ(t), q̇(t) and power, τ_meas against the model
    for a recorded run, and q(t) against the target for a simulate run).

    A legged robot is judged standing with --base floating --contact FOOT… (the whole
    body; the stance's balance, from --srdf/--stance or joints at 0); with --trajectory,
    its τ(t) then takes the base's pose columns and the contacts carry every row.

    The same inputs always give the same bytes (seeded samples, no timestamp unless
    asked), so reports can be committed and diffed. A robot with several end effectors
    needs --payload-frame with --payload.

    \b
    Example:
      robodyn report ir6 --payload "5 kg" -o ir6.html
      robodyn report scara -o scara.md
      robodyn report quadruped --base floating --contact FL_foot --contact FR_foot \
          --contact HL_foot --contact HR_foot -o quadruped.html
    """
    if Path(output).suffix.lower() in SUFFIXES:  # names another format
        resolve_format(None, output, ("html", "md"), "html")
    if not output.lower().endswith((".html", ".htm", ".md", ".markdown")):
        raise click.UsageError(f"--output {output}: a report is FILE.html or FILE.md")
    options, fail_on, config = check_settings(settings, load, sources, base, contacts,
                                              stance, fail_on_default="never")
    fields = {name: getattr(options, name) for name in options.__dataclass_fields__}
    with progress_bar("report") as bar:
        made = make_report(
            robot, output, trajectory=trajectory, topic=topic, time_source=time_source or "auto",
            rotors=load.rotors, friction=load.friction,
            fail_on=fail_on, command=command_line(),
            config=None if config is None else str(config),
            protected=tuple(inputs_of(robot, load.rotors, trajectory, stance.srdf)),
            timestamp=timestamp, on_progress=bar, **fields)
    verdict = f"{HEADLINES[made.result.verdict]}: {tally(made.result.counts())}"
    click.echo(one_line(f"{output}: {verdict}", MAX_LINE), err=True)
    sys.exit(made.exit_code)
