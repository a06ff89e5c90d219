"""The child side's failures: a located one-line failure, and a refused read or budget."""

from __future__ import annotations


class XacroFailure(Exception):
    """A located, one-line expansion failure."""

    def __init__(self, file: str | None, line: int | None, message: str,
                 calls: list[tuple[str, int, str]] | None = None) -> None:
        super().__init__(message)
        self.file, self.line, self.message = file, line, message
        self.calls = calls or []  # (file, line, macro), innermost first


class Refused(Exception):
    """A read outside the sandbox (never swallowed by `optional="true"`)."""
