"""xacro's exceptions as one located line (child side of the expansion).

xacro wraps causes (`XacroException.exc`): NameError, OSError, its `ArgException` and
`SubstitutionException`, the sandbox's refusals; its messages span several lines and
name no line. Here the innermost useful message is kept, on one line, located at the
element being processed, with the macro calls that led there.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from robodyn.description.packages import ResolveError
from robodyn.description.xacro.failures import Refused, XacroFailure
from robodyn.description.xacro.guard import UnsafeExpression

if TYPE_CHECKING:
    from xml.dom.minidom import Element


def _one_line(text: object) -> str:
    return " ".join(part.strip() for part in str(text).splitlines() if part.strip())


def message(exc: BaseException) -> str:
    """The innermost useful message of a xacro exception chain, on one line."""
    import xacro
    import xacro.substitution_args as sa

    inner = getattr(exc, "exc", None)
    suffix = _one_line(getattr(exc, "suffix", None) or "")
    tail = f" {suffix}" if suffix else ""
    if isinstance(inner, sa.ArgException):
        return (f"undefined xacro argument '{inner}' (hint: declare <xacro:arg name=\"{inner}\" "
                f"default=…/> or pass --xacro-arg {inner}:=VALUE)")
    for cause in (inner, exc):
        if isinstance(cause, ResolveError | Refused | UnsafeExpression
                      | sa.SubstitutionException):
            return _one_line(cause) + tail
    error = inner if isinstance(inner, OSError) else exc if isinstance(exc, OSError) else None
    if error is not None:
        hint = (" (hint: xacro:include takes a file path; write $(find pkg)/… instead of "
                "package://pkg/…)") if "package:/" in str(error.filename) else ""
        return f"cannot include {error.filename}: {error.strerror}{hint}"
    if isinstance(inner, NameError):
        return _one_line(f"undefined property or name: {inner}") + tail
    if isinstance(inner, MemoryError) or isinstance(exc, MemoryError):
        return "out of memory (a huge string or list?)" + tail
    if isinstance(exc, RecursionError):
        return "recursion too deep (a macro or include that calls itself?)"
    if isinstance(exc, xacro.XacroException) and inner is not None and str(
            super(xacro.XacroException, exc).__str__()) in ("", "None"):  # no text of its own
        return _one_line(f"{type(inner).__name__}: {inner}") + tail
    return _one_line(str(exc) or type(exc).__name__)


def describe(exc: BaseException, node: Element | None, active: list[tuple[str, int, str]],
             top: Path) -> XacroFailure:
    """A located failure for an exception raised while `node` was being processed."""
    source = getattr(node, "_rd_src", None) if node is not None else None
    file, line = source if source else (str(top), None)
    calls = [*getattr(node, "_rd_calls", ()), *reversed(active)] if node is not None \
        else list(reversed(active))
    if calls and (calls[0][0], calls[0][1]) == (file, line):
        calls = calls[1:]  # the error is at the call itself
    return XacroFailure(file, line, message(exc), calls)
