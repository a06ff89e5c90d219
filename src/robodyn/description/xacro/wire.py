"""What the xacro parent and its sandboxed child send each other, as JSON lines: for
type checking only (neither side imports this module at run time)."""

from __future__ import annotations

from typing import TypedDict


class Request(TypedDict):
    """The parent's request: the file, its sources, the limits, where robodyn/ is."""

    path: str
    args: dict[str, str]
    package_paths: dict[str, str]
    ros_package_path: list[str]
    timeout: float
    memory: int
    code: str


class Answer(TypedDict, total=False):
    """The child's answer: the expansion ("xml", "files", "sources", "warnings",
    "read"), or an "error" located at "file", "line" through the macro "calls"."""

    xml: str
    files: list[str]
    sources: list[list | None]
    warnings: list[str]
    read: list[str]
    error: str
    file: str | None
    line: int | None
    calls: list[tuple[str, int, str]]
