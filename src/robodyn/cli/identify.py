"""`robodyn identify`: fit a robot's parameters to recorded runs, write them back.

The command's body is a dispatch point: `robodyn --help` loads this module, so what
needs numpy (the identification, its renderers and report) is imported when it runs.
"""

from __future__ import annotations

import click

from robodyn.calc.options import SourceOptions
from robodyn.cli import cli
from robodyn.cli.options import FILE, FILE_OR_DASH, TIME_SOURCE, TOPIC, robot_argument
from robodyn.cli.output import (
    check_distinct,
    check_suffix,
    emit,
    resolve_format,
    same_path,
)
from robodyn.errors import visible
from robodyn.files import check_output

FORMATS = ("table", "json", "md")
REPORT_SUFFIXES = (".html", ".htm", ".md", ".markdown")  # reports.pages.FORMATS


@cli.command()
@robot_argument()
@click.option("--trajectory", "trajectories", multiple=True, required=True,
              type=FILE_OR_DASH, metavar="RUN",
              help="A run with measured torques (CSV/Parquet with tau_<joint>, a bag, "
                   "ros2 topic echo output); repeatable.")
@click.option("--output", "-o", type=FILE, metavar="NEW.urdf",
              help="Write the URDF with the identified inertials and <dynamics>.")
@click.option("--rotors-output", type=FILE, metavar="NEW.toml",
              help="Write each joint's armature and offset (the --rotors format).")
@click.option("--validate", type=FILE, metavar="RUN3",
              help="A run held out for validation (default: the last --holdout of each).")
@click.option("--holdout", metavar="SHARE",
              help="The share of each run's end held out when no --validate is given "
                   "(default 30%; not with --validate).")
@click.option("--rotors", type=FILE, metavar="TOML",
              help="A rotor side file whose armature and friction join the URDF's prior.")
@click.option("--no-offsets", is_flag=True, help="Identify no constant torque offsets.")
@click.option("--base", type=click.Choice(["fixed", "floating"]), default="fixed",
              show_default=True,
              help="The robot's base; identification is for fixed-base robots today "
                   "(floating is refused, exit 3).")
@click.option("--smooth", default="auto", metavar="auto|off|SECONDS",
              help="How derivatives are taken (as inverse --trajectory).")
@TOPIC
@TIME_SOURCE
@click.option("--trajectory-units", metavar="UNITS",
              help="Units of values whose header has none, e.g. \"deg\" or \"deg, ms\" "
                   "(as inverse --trajectory).")
@click.option("--summary", type=FILE_OR_DASH, metavar="FILE",
              help="Write the summary to FILE instead of stdout.")
@click.option("--format", "fmt", type=click.Choice(FORMATS), default=None,
              help="The summary's format (default: from --summary's suffix, else table).")
@click.option("--report", type=FILE, metavar="FILE",
              help="Write the report with plots: FILE.html (one page) or FILE.md (its "
                   "SVG plots in FILE-plots/).")
def identify(robot: str, sources: SourceOptions, trajectories: tuple[str, ...],
             output: str | None, rotors_output: str | None, validate: str | None,
             holdout: str | None, rotors: str | None, no_offsets: bool, base: str, smooth: str,
             topic: str | None, time_source: str | None, trajectory_units: str | None,
             summary: str | None, fmt: str | None, report: str | None) -> None:
    """Identify a robot's link inertials, joint friction, rotor inertia and torque
    offsets from runs with measured torques, and write them back.

    The fit is physically consistent (every link a real body: pseudo-inertia positive
    definite, masses, armature, damping and Coulomb friction ≥ 0) and pulled toward the
    URDF's own values where the runs cannot see a parameter. NEW.urdf is the input with
    its <inertial> and <dynamics damping friction> replaced, comments and formatting
    kept; NEW.toml gives armature and offset per joint for --rotors. The summary shows
    per-joint residuals before and after, on the fit and the held-out part. Exit 3 for
    a run that cannot be fitted (nothing is written). --report adds the plots:
    measured against predicted torque, residual spectra, the parameter changes.

    \b
    Example:
      robodyn identify ir6 --trajectory run.csv --validate run3.csv \\
          --output ir6.identified.urdf --rotors-output ir6.rotors.toml \\
          --report identify.html
      robodyn inverse ir6.identified.urdf --rotors ir6.rotors.toml --trajectory run3.csv
    """
    from robodyn.calc.identify import identify as run_identify
    from robodyn.render.identification import RENDERERS
    from robodyn.reports.identification import write_identification_report

    window: str | float = float(smooth) if smooth.replace(".", "", 1).isdigit() else smooth
    inputs = [*trajectories, *([validate] if validate else [])]
    fmt = check_outputs(trajectories, validate, output, rotors_output, summary, fmt, report)
    for target in (summary, report):
        if target not in (None, "-"):
            check_output(target, [*inputs, robot, *([rotors] if rotors else [])])
    found = run_identify(
        robot, list(trajectories), output=output, rotors_output=rotors_output,
        validate=validate, holdout=holdout, rotors=rotors, offsets=not no_offsets,
        smooth=window, units=trajectory_units, topic=topic, time_source=time_source or "auto",
        xacro_args=sources.xacro_args, package_paths=sources.package_paths, base=base)
    if report is not None:
        write_identification_report(found, report, [*inputs, found.source,
                                                    *([rotors] if rotors else [])])
    text = visible(RENDERERS[fmt](found), json=fmt == "json")
    emit(text, None if summary == "-" else summary, inputs)


def check_outputs(trajectories: tuple[str, ...], validate: str | None, output: str | None,
                  rotors_output: str | None, summary: str | None, fmt: str | None,
                  report: str | None = None) -> str:
    """The summary's format, once the runs and outputs are known to make sense: no run
    given twice or both fitted and held out, -o a .urdf (or .xml), --rotors-output a
    .toml, --summary a suffix robodyn writes, --report .html or .md, and no two outputs
    one file.

    Raises:
        click.UsageError: any of these (exit 2), before anything is read or written.
    """
    runs = [("--trajectory", path) for path in trajectories if path != "-"]
    runs += [("--validate", validate)] if validate else []
    for i, (first, a) in enumerate(runs):
        for second, b in runs[i + 1:]:
            if same_path(a, b):
                raise click.UsageError(
                    f"{first} {a} and {second} {b} are the same run"
                    + ("; the held-out run must not be one that is fitted"
                       if second == "--validate" else "; give each run once"))
    check_distinct({"--output": output, "--rotors-output": rotors_output,
                    "--summary": summary, "--report": report})
    check_suffix("--output", output, (".urdf", ".xml"), "the identified URDF")
    check_suffix("--rotors-output", rotors_output, (".toml",), "the rotor file (--rotors)")
    check_suffix("--report", report, REPORT_SUFFIXES, "the report")
    return resolve_format(fmt, summary, FORMATS, "table", "--summary")
