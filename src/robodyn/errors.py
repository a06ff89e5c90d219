"""The errors robodyn raises; everything a user can cause is a `RobodynError`.

The command-line interface turns these into one `Error: …` line and exit code 3.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable

# What must never reach a terminal or a reader raw: C0 and C1 controls, DEL, the line and
# paragraph separators, the bidirectional marks and overrides (a "Trojan Source"
# U+202E reverses the text after it) and the invisible characters. Compiled on first use.
_BIDI = "\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069"
# invisible characters that make two names look alike ("base\u200blink"): soft hyphen,
# zero-width space, word joiner and invisible operators, zero-width no-break space
# (ZWJ and ZWNJ stay: scripts and emoji need them)
_INVISIBLE = "\u00ad\u200b\u2060-\u2064\ufeff"
_CONTROL = f"[\\x00-\\x1f\\x7f-\\x9f\\u2028\\u2029{_BIDI}{_INVISIBLE}]"
# tab and newline kept:
_UNSAFE = f"[\\x00-\\x08\\x0b-\\x1f\\x7f-\\x9f\\u2028\\u2029{_BIDI}{_INVISIBLE}]"
MAX_VALUE = 500  # characters of one value a message shows (a 1 MB column name is cut)
MAX_LINE = 2000  # characters of a whole `Error:` or warning line
MAX_LISTED = 20  # alternatives a message lists (topics, names)


class RobodynError(Exception):
    """Base class of every error a user's input or model can cause.

    Args:
        message: what is wrong, naming the file, element and value.
        hint: what to do about it, or None.
    """

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.hint = hint

    def __str__(self) -> str:
        return self.message if self.hint is None else f"{self.message} (hint: {self.hint})"

    def __reduce__(self) -> tuple:
        """Pickled as its attributes (subclasses' arguments differ from `args`): `check
        --jobs` sends findings' problems from worker processes."""
        return _restore, (type(self), self.args, self.__dict__)


def _restore(kind: type[RobodynError], args: tuple, state: dict) -> RobodynError:
    error: RobodynError = Exception.__new__(kind)
    error.args = args
    error.__dict__.update(state)
    return error


class InputError(RobodynError):
    """Bad input: an unreadable or invalid URDF, a bad value, an unknown frame."""


class URDFError(InputError):
    """A URDF that cannot be read or is not a valid robot description.

    Args:
        path: the file, as the user named it.
        line: the line of the offending element, or None.
        message: what is wrong with it.
        hint: what to do about it.
        rule: the check rule it is a finding of (structure family).
        subject: the link or joint concerned, or None.
        fatal: whether the description cannot be built at all (False: `check` can go on
            without the offending element, e.g. a mimic of a joint that does not exist).
        cosmetic: whether leaving the element out changes no dynamics (a broken
            <visual>): calculations go on with a warning.
        file: the file `line` is in when it is not `path` (a xacro include), or None.
        line_kind: what `line` counts: "urdf", "xacro-source" or "xacro-expansion"
            (a line of the expanded text, when the xacro source is unknown).
        calls: for a xacro source, the macro calls that produced the element,
            innermost first: (file, line, macro name).
    """

    def __init__(
        self, path: str, line: int | None, message: str, hint: str | None = None,
        rule: str = "S004", subject: str | None = None, fatal: bool = True,
        cosmetic: bool = False, file: str | None = None, line_kind: str = "urdf",
        calls: tuple[tuple[str, int, str], ...] = (),
    ) -> None:
        super().__init__(f"{where(path, line, file, line_kind)}: {message}{chain(calls)}", hint)
        self.path = path
        self.line = line
        self.detail = message
        self.rule = rule
        self.subject = subject
        self.fatal = fatal
        self.cosmetic = cosmetic
        self.file = file
        self.line_kind = line_kind
        self.calls = calls
        self.problems: tuple[URDFError, ...] = ()  # every problem of the file, when known


def where(path: str, line: int | None, file: str | None = None,
          line_kind: str = "urdf") -> str:
    """'robot.urdf:12', 'common.xacro:12', 'robot.urdf.xacro (line 40 of its xacro
    expansion)' or 'robot.urdf'."""
    if line is None:
        return file or path
    if line_kind == "xacro-expansion":
        return f"{path} (line {line} of its xacro expansion)"
    return f"{file or path}:{line}"


def chain(calls: tuple[tuple[str, int, str], ...], shown: int = 2) -> str:
    """' (in macro 'leg' called at robot.urdf.xacro:40)' for the innermost calls."""
    text = "".join(f" (in macro '{name}' called at {file}:{line})"
                   for file, line, name in calls[:shown])
    return text + (f" (… {len(calls) - shown} more)" if len(calls) > shown else "")


class ModelError(RobodynError):
    """A description that parses but gives no usable dynamic model."""


class OptionError(InputError):
    """A missing or clashing option (or argument of the API): the command line's usage
    error, exit 2."""


class NameNotFound(InputError):
    """A joint, frame or other name that does not exist; suggests the closest ones.

    Args:
        what: where the name came from ("--frame", "--q").
        kind: what it names ("frame", "joint").
        name: the name given.
        names: the names that exist.
    """

    def __init__(self, what: str, kind: str, name: str, names: Iterable[str]) -> None:
        name = str(name)  # an API caller's frame=3 is "no frame named '3'", not a TypeError
        self.name = name
        self.names = list(names)
        close = difflib.get_close_matches(name, self.names, n=1, cutoff=0.5)
        hint = (f"did you mean '{close[0]}'? " if close else "") + (
            f"the names are {listed(self.names)}")
        super().__init__(f"{what}: no {kind} named '{name}'", hint)


def one_line(text: str, limit: int = MAX_VALUE) -> str:
    """A message safe to print as one line: control characters, newlines and bidi
    marks escaped (`visible`), and at most `limit` characters of `text` shown (then
    "… (N more characters)"): a value in a message, or (limit=MAX_LINE) a whole line."""
    cut = text if len(text) <= limit else text[:limit]
    shown = cut if cut.isprintable() else re.sub(_CONTROL, _escaped, cut)
    return shown if cut is text else f"{shown}… ({len(text) - limit} more characters)"


def listed(items: Iterable[str], limit: int = MAX_LISTED) -> str:
    """'a, b, c' for at most `limit` items, then '… and N more'; each item cut as
    `one_line` cuts a value."""
    every = list(items)
    shown = ", ".join(one_line(item) for item in every[:limit])
    return shown + (f" … and {len(every) - limit} more" if len(every) > limit else "")


def visible(text: str, json: bool = False) -> str:
    """Text safe to show or write: every control character but tab and newline, DEL, the
    C1 controls, U+2028/9 and the bidi marks and overrides escaped as `\\x00`,
    `\\u202e` (as `\\u0000` in JSON text, where that is the string's own escape).
    What renderers return passes through it (`render.shown`)."""
    if re.search(_UNSAFE, text) is None:
        return text  # the usual output: nothing to escape
    return re.sub(_UNSAFE, _json_escaped if json else _escaped, text)


def inline(text: str) -> str:
    """`visible`, and tab, newline and carriage return escaped too (`\\n`): a name or
    value from a file as one line of a table row, a Markdown row, an annotation or a
    message, whatever it holds (no length cut: `one_line` cuts)."""
    if re.search(_CONTROL, text) is None:
        return text
    return re.sub(_CONTROL, _escaped, text)


def unsafe_characters(text: str) -> list[str]:
    """The distinct characters of `text` that `inline` escapes (controls, newlines and
    tabs included, DEL, C1, U+2028/9, bidi marks, invisible characters), in order of
    first appearance."""
    return list(dict.fromkeys(re.findall(_CONTROL, text)))


def _escaped(match: re.Match[str]) -> str:
    return match.group().encode("unicode_escape").decode("ascii")


def _json_escaped(match: re.Match[str]) -> str:
    return f"\\u{ord(match.group()):04x}"
