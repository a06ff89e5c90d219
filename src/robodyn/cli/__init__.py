"""The `robodyn` command line: parse strings, call one API function, render, exit.

Exit codes: 0 success; 1 check found findings at or above --fail-on (or a trajectory
exceeded a limit with --fail-on-limits); 2 usage error; 3 input or model error (one
`Error: …` line); 4 internal error; 130 interrupted (Ctrl-C); 141 output pipe closed.
A command's module is imported only when the command runs (or when --help lists them
all, which loads numpy with them): the group's `COMMANDS` registry is the CLI's dispatch
point. The heavy libraries (pint, rich, pyarrow, matplotlib…) load only inside the
commands that use them.
"""

from __future__ import annotations

import errno
import importlib
import os
import sys
from typing import Any, TypeGuard

import click

from robodyn import __version__
from robodyn.errors import MAX_LINE, OptionError, RobodynError, one_line

EXIT_FINDINGS = 1
EXIT_USAGE = 2
EXIT_INPUT_ERROR = 3
EXIT_INTERNAL_ERROR = 4
EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 141
# A write that fails for want of room: robodyn's own file writes name their path
# (robodyn.files), so one without a path is the write to stdout (`> /dev/full`).
FULL_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)


COMMANDS = {  # each command → the module of robodyn.cli that defines it
    "inverse": "motion", "forward": "motion", "gravity": "calculate",
    "wrench": "calculate", "check": "check", "fix": "fix", "joints": "joints",
    "report": "report", "simulate": "simulate", "excite": "excite", "diff": "diff",
    "identify": "identify",
}

# Each command's one-line help, as `robodyn --help` lists it without importing the
# command modules (which load numpy and Pinocchio: ~0.25 s). The first paragraph of each
# command's docstring; tests/cli/test_help.py holds them equal.
SUMMARIES = {
    "check": "Lint URDF mass properties and run engineering diagnostics on the model.",
    "diff": "Compare two versions of a robot: semantic changes, dynamic consequences, and "
            "the findings the change introduced.",
    "excite": "Write an excitation trajectory whose regressor is well conditioned.",
    "fix": "Correct the mass properties that have a sure correction; say why for the rest.",
    "forward": "Joint accelerations q̈ that torques τ produce at (q, q̇): forward dynamics.",
    "gravity": "Holding torques g(q) of a pose; with --payload, with and without it.",
    "identify": "Identify a robot's link inertials, joint friction, rotor inertia and "
                "torque offsets from runs with measured torques, and write them back.",
    "inverse": "Joint torques τ that a state (q, q̇, q̈) requires: inverse dynamics.",
    "joints": "The robot's joints in the order every vector follows, with type, limits "
              "and links.",
    "report": "Write a report of one robot a design review can read: the verdict, the "
              "findings, the model's links and joints, every diagnostic with its measured "
              "numbers, and plots (energy drift, holding torques against the effort "
              "limits, payload capacity, the spectrum of M; with --trajectory, τ(t), q̇(t) "
              "and power, τ_meas against the model for a recorded run, and q(t) against "
              "the target for a simulate run).",
    "simulate": "Integrate the equation of motion under a controller and summarise the "
                "run.",
    "wrench": "Joint torques τ = Jᵀ F that balance a wrench the robot exerts at a frame.",
}


class RobodynGroup(click.Group):
    """A click group that turns our errors into one line and the contract's exit code,
    and imports a command's module when the command is asked for."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(COMMANDS)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The command list of `robodyn --help`, from SUMMARIES: no command module (and so
        no numpy or Pinocchio) is imported to print it."""
        names = self.list_commands(ctx)
        limit = formatter.width - 6 - max(len(name) for name in names)
        rows = [(name, click.Command(name, help=SUMMARIES[name]).get_short_help_str(limit))
                for name in names]
        with formatter.section("Commands"):
            formatter.write_dl(rows)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name not in self.commands and name in COMMANDS:
            importlib.import_module(f"robodyn.cli.{COMMANDS[name]}")
        command = super().get_command(ctx, name)
        if command is not None and not any(p.name == "debug" for p in command.params):
            command.params.append(_debug_option())
        return command

    def main(self, *args: Any, **kwargs: Any) -> Any:  # click's own, passed through
        if "_ROBODYN_COMPLETE" in os.environ:  # a shell asks for completions
            importlib.import_module("robodyn.cli.bash_completion")
        return super().main(*args, **kwargs)

    def invoke(self, ctx: click.Context) -> object:
        files = sys.modules.get("robodyn.files")
        if files is not None:  # a command run before in this process (tests, the API)
            files.forget_reads()
        try:
            return super().invoke(ctx)
        except OptionError as exc:  # a missing or clashing option: a usage error
            click.echo(f"Error: {one_line(str(exc), MAX_LINE)}", err=True)
            ctx.exit(EXIT_USAGE)
        except RobodynError as exc:
            click.echo(f"Error: {one_line(str(exc), MAX_LINE)}", err=True)
            ctx.exit(EXIT_INPUT_ERROR)
        except (click.exceptions.Exit, click.ClickException, click.Abort):
            raise
        except KeyboardInterrupt:
            click.echo("Interrupted: nothing was written", err=True)
            ctx.exit(EXIT_INTERRUPTED)
        except BrokenPipeError:
            _silence_stdout()
            ctx.exit(EXIT_BROKEN_PIPE)
        except Exception as exc:
            if _stdout_full(exc):  # not a defect of robodyn's: no traceback, no exit 4
                _report_stdout_full(exc)
                ctx.exit(EXIT_INPUT_ERROR)
            if (ctx.obj or {}).get("debug") or os.environ.get("ROBODYN_DEBUG"):
                raise
            if isinstance(exc, OSError) and exc.filename is not None:  # a path the system
                click.echo(f"Error: {one_line(str(exc.filename))}: "  # refuses (too long)
                           f"{one_line(exc.strerror or str(exc))}", err=True)
                ctx.exit(EXIT_INPUT_ERROR)
            first = str(exc).splitlines()[0] if str(exc) else ""
            click.echo(f"Internal error: {type(exc).__name__}: {one_line(first)}; "
                       f"rerun with --debug for a traceback (robodyn --debug "
                       f"{ctx.invoked_subcommand or 'COMMAND'} …)", err=True)
            ctx.exit(EXIT_INTERNAL_ERROR)


def _debug_option() -> click.Option:
    """`--debug` after the command too (`robodyn check --debug …`): the group's flag."""
    def set_debug(ctx: click.Context, _param: click.Parameter, value: bool) -> None:
        if value:  # the group's {"debug": …}, which every command's context shares
            ctx.ensure_object(dict)["debug"] = True
    return click.Option(["--debug"], is_flag=True, expose_value=False, is_eager=True,
                        callback=set_debug, help="Show a traceback for internal errors.")


def _stdout_full(exc: BaseException) -> TypeGuard[OSError]:
    """Whether `exc` is stdout's disk being full (an OSError of FULL_ERRNOS, no path)."""
    return isinstance(exc, OSError) and exc.filename is None and exc.errno in FULL_ERRNOS


def _report_stdout_full(exc: OSError) -> None:
    """The one error line of a full stdout; what is left unwritten goes nowhere."""
    _silence_stdout()
    click.echo(f"Error: standard output: cannot write: {exc.strerror}", err=True)


def _silence_stdout() -> None:
    """After the reader of stdout went away, let Python's exit flush into nothing."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


@click.group(cls=RobodynGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--debug", is_flag=True, help="Show a traceback for internal errors.")
@click.version_option(__version__, prog_name="robodyn",
                      message="%(prog)s, version %(version)s")  # click's, without gettext
@click.pass_context
def cli(ctx: click.Context, debug: bool) -> None:
    """Robot dynamics at the terminal: torques, accelerations, holding torques, Jᵀ F,
    and a linter of URDF mass properties.

    ROBOT is a .urdf or .urdf.xacro file or a bundled sample robot: pendulum,
    two_link_arm, ir6, scara, quadruped.
    Values take units ("30 deg", "100 mm", "5 N*m"); plain numbers are SI.

    \b
    Example:
      robodyn gravity ir6 --q "0, -45 deg, 90 deg, 0, 0, 0"
    """
    ctx.obj = {"debug": debug}


def main() -> None:
    """The console script's entry point.

    BLAS runs on one thread unless the user says otherwise: robodyn's matrices are small
    (≤ 150 joints), where OpenBLAS's pool costs ~65 ms to start and makes eigh 12–37×
    slower on two shared cores; Pinocchio's own pool does the batch work.
    """
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    try:
        cli(prog_name="robodyn")
    except KeyboardInterrupt:  # raised outside a command (while click parses)
        sys.exit(EXIT_INTERRUPTED)
    except BrokenPipeError:
        _silence_stdout()
        sys.exit(EXIT_BROKEN_PIPE)
    except OSError as exc:  # while click parses: --help, --version into a full disk
        if not _stdout_full(exc):
            raise
        _report_stdout_full(exc)
        sys.exit(EXIT_INPUT_ERROR)
    except SystemExit:  # click ends every run so; Python's own exit follows
        _flush_stdout()
        raise


def _flush_stdout() -> None:
    """Flush stdout before Python's exit, so a reader gone after the command's last line
    is a quiet exit 141, not 'Exception ignored' at the interpreter's teardown."""
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
        sys.exit(EXIT_BROKEN_PIPE)
    except (OSError, ValueError):
        pass
