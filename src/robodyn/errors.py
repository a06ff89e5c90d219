"""The errors robodyn raises; everything a user can cause is a `RobodynError`.

The command-line interface turns these into one `Error: …` line and exit code 3.
"""

from __future__ import annotations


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


class InputError(RobodynError):
    """Bad input: an unreadable or invalid URDF, a bad value, an unknown frame."""


class URDFError(InputError):
    """A URDF that cannot be read or is not a valid robot description.

    Args:
        path: the file.
        line: the line of the offending element, or None.
        message: what is wrong with it.
        hint: what to do about it.
        rule: the check rule it is a finding of (structure family).
        subject: the link or joint concerned, or None.
        fatal: whether the description cannot be built at all (False: `check` can go on
            without the offending element, e.g. a mimic of a joint that does not exist).
    """

    def __init__(
        self, path: str, line: int | None, message: str, hint: str | None = None,
        rule: str = "S004", subject: str | None = None, fatal: bool = True,
    ) -> None:
        where = path if line is None else f"{path}:{line}"
        super().__init__(f"{where}: {message}", hint)
        self.path = path
        self.line = line
        self.detail = message
        self.rule = rule
        self.subject = subject
        self.fatal = fatal


class ModelError(RobodynError):
    """A description that parses but gives no usable dynamic model."""
