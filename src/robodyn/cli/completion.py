"""Shell completion: robots for ROBOT; frame and joint names of the robot on the line.

click drives it (`_ROBODYN_COMPLETE=bash_source robodyn` prints the script to source;
zsh_source and fish_source likewise). The robot already typed on the command line is
read with lxml only (no model is built); completion never fails and never prints: a
robot that cannot be read completes nothing.

The completion functions return plain strings (click makes each a CompletionItem) and
import click's completion module only for the one answer that carries a type and help
(`complete_robot`), so that a command's start-up never loads it; bash's word breaking is
handled by `cli/bash_completion.py`, registered by the group's `main`.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

import click

from robodyn.description.load import load_description
from robodyn.description.samples import sample_robots

if TYPE_CHECKING:
    from click.shell_completion import CompletionItem

    from robodyn.description.records import Description

_NAMED = r"([^\s,=\[\]]+)\s*="  # a `name=` of a name=value vector


def complete_robot(ctx: click.Context, param: click.Parameter,
                   incomplete: str) -> list[CompletionItem]:
    """Files (the shell completes them), and the bundled robots whose names match."""
    # Dispatch point: click's completion module, loaded only when a shell asks.
    from click.shell_completion import CompletionItem

    try:
        names = [name for name in sample_robots() if name.startswith(incomplete)]
    except Exception:  # completion must never fail
        names = []
    return [CompletionItem(incomplete, type="file"),
            *(CompletionItem(name, help="bundled robot") for name in names)]


def complete_frame(ctx: click.Context, param: click.Parameter,
                   incomplete: str) -> list[str]:
    """The frames (links, then joints) of the robot on the command line that match."""
    description = _description(ctx)
    if description is None:
        return []
    names = [link.name for link in description.links] + [
        joint.name for joint in description.joints]
    return [name for name in dict.fromkeys(names) if name.startswith(incomplete)]


def complete_contact(ctx: click.Context, param: click.Parameter,
                     incomplete: str) -> list[str]:
    """FRAME[:point|:6d]: the frames that match, then the contact kinds after a colon."""
    frame, colon, kind = incomplete.partition(":")
    if not colon:
        return complete_frame(ctx, param, incomplete)
    return [f"{frame}:{name}" for name in ("point", "6d") if name.startswith(kind)]


def complete_joint(ctx: click.Context, param: click.Parameter,
                   incomplete: str) -> list[str]:
    """The moving joints of the robot on the command line that match (for --lock)."""
    return [name for name in _joints(ctx) if name.startswith(incomplete)]


def complete_joint_values(ctx: click.Context, param: click.Parameter,
                          incomplete: str) -> list[str]:
    """`name=` for the next entry of a name=value vector, joints not yet named.

    "elbow=0.5,sh" completes to "elbow=0.5,shoulder_pan=", "elbow=0.5,shoulder_lift=";
    nothing is offered inside a value or after positional values.
    """
    cut = max(incomplete.rfind(","), incomplete.rfind(" ")) + 1
    head, last = incomplete[:cut], incomplete[cut:]
    if "=" in last or (head.strip(" ,[") and "=" not in head):
        return []
    named = set(re.findall(_NAMED, head))
    return [f"{head}{name}=" for name in _joints(ctx)
            if name.startswith(last) and name not in named]


def _joints(ctx: click.Context) -> list[str]:
    """The moving, non-mimic joints of the robot on the command line, in file order."""
    description = _description(ctx)
    return [] if description is None else [j.name for j in description.joints if j.moves]


def _description(ctx: click.Context) -> Description | None:
    """The description of the ROBOT on the command line, or None (never an error).

    While an option still waits for its value, click leaves the positional arguments
    unprocessed in `ctx.args`; ROBOT is then the first of them.
    """
    robots = ctx.params.get("robots") or ()
    robot = ctx.params.get("robot") or (robots[0] if robots else None) or next(
        iter(ctx.args), None)
    if not robot:
        return None
    try:
        return load_description(str(robot), lenient=True)
    except Exception:  # completion must never fail or print
        return None
