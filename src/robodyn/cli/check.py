"""`robodyn check`: lint URDF mass properties and run the engineering diagnostics."""

from __future__ import annotations

import sys
from dataclasses import replace
from typing import TYPE_CHECKING

import click

from robodyn.calc.check_settings import CheckSettings
from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    OutputOptions,
    SourceOptions,
    StanceOptions,
)
from robodyn.checks.runner import check_paths, find_urdfs
from robodyn.cli import cli
from robodyn.cli.completion import complete_frame, complete_robot
from robodyn.cli.options import FILE_OR_DASH, gather, output_record, source_options
from robodyn.cli.output import emit, resolve_format
from robodyn.cli.progress import counted, progress_bar
from robodyn.cli.settings import (
    FAIL_ON,
    check_settings,
    check_settings_options,
    command_line,
    stance_options,
)
from robodyn.files import check_output
from robodyn.render import check_renderer
from robodyn.reports import check_pages
from robodyn.reports.pages import refuse_foreign_pages
from robodyn.reports.robot_report import from_check

if TYPE_CHECKING:
    from robodyn.checks.options import CheckOptions
    from robodyn.findings import CheckReport

CHECK_FORMATS = ("text", "json", "github", "sarif", "junit", "md", "html")
REPORT_FORMATS = ("md", "html")


@cli.command()
@click.argument("robots", nargs=-1, required=True, metavar="ROBOT...",
                shell_complete=complete_robot)
@source_options
@click.option("--format", "fmt", type=click.Choice(CHECK_FORMATS),
              help="Report format (default: from --output's suffix, else text). md and "
                   "html are the full reports, with a page per robot.")
@click.option("--output", "-o", type=FILE_OR_DASH,
              metavar="FILE", help="Write the report to FILE (atomically); - is stdout.")
@click.option("--fail-on", type=click.Choice(FAIL_ON),
              help="Exit 1 when a finding is at or above this (default error).")
@check_settings_options
@click.option("--gravity", metavar="\"GX GY GZ\"", help="Gravity [m/s²] (0 0 -9.81).")
@click.option("--payload", metavar="MASS", help="Assess a payload, e.g. \"5 kg\".")
@click.option("--payload-frame", metavar="FRAME", shell_complete=complete_frame,
              help="Frame carrying the payload.")
@click.option("--payload-com", metavar="\"X Y Z\"", help="Payload centre of mass [m].")
@stance_options
@click.option("--jobs", "-j", type=click.IntRange(1, 64),
              help="Files checked at once (default: one per core).")
@gather("load", LoadOptions, ("gravity", "payload", "payload_frame", "payload_com"))
@output_record
def check(robots: tuple[str, ...], sources: SourceOptions, output: OutputOptions,
          settings: CheckSettings, load: LoadOptions, base: BaseOptions,
          contacts: ContactOptions, stance: StanceOptions) -> None:
    """Lint URDF mass properties and run engineering diagnostics on the model.

    ROBOT is a .urdf or .urdf.xacro file, a folder (searched for both) or a bundled
    robot. A file
    that exists but cannot be read is an error finding and the others are still
    checked; a path that does not exist, or a folder with no URDF, is an input error
    (exit 3, whatever --fail-on). Exit 0: nothing at or above --fail-on; 1: something
    is; 2: usage error; 3: bad input.

    --format html or md (or -o FILE.html / FILE.md) writes the full report of each
    robot (see `robodyn report`); for several robots, FILE is an index linking one
    page per robot, written beside it.

    \b
    Example:
      robodyn check ir6 scara --fail-on warning
      robodyn check ir6 scara -o check.html
    """
    options, fail_on, config = check_settings(settings, load, sources, base, contacts,
                                              stance)
    if output.output not in (None, "-"):  # naming an input: the first thing to say
        check_output(output.output, [*robots, *([str(config)] if config else [])])
    fmt = resolve_format(output.fmt, output.output, CHECK_FORMATS, "text")
    if fmt in REPORT_FORMATS:
        options = replace(options, collect=True)
    paths = find_urdfs(robots)
    if fmt in REPORT_FORMATS:  # a page that would replace someone's file: before any work
        refuse_foreign_pages(paths, output.output, fmt)
    with progress_bar("checking") as update:
        report = check_paths(paths, options, counted(update, len(paths)))
    report.config = None if config is None else str(config)
    inputs = paths + ([str(config)] if config else [])
    if fmt in REPORT_FORMATS:
        _write_reports(report, options, fail_on, fmt, output.output, inputs)
    else:
        emit(check_renderer(fmt)(report, fail_on), output.output, inputs)
    sys.exit(report.exit_code(fail_on))


def _write_reports(report: CheckReport, settings: CheckOptions, fail_on: str, fmt: str,
                   output: str | None, inputs: list[str]) -> None:
    """check's HTML or Markdown: the full report of each robot (and an index)."""
    command = command_line()
    pages = [from_check(result, settings, fail_on, command, report.config)
             for result in report.results]
    text = check_pages(pages, output, fmt, command, fail_on, report.exit_code(fail_on),
                       inputs)
    if text is not None:
        click.echo(text, nl=False)
