"""The table formats of trajectories and τ(t) files, chosen by the file's suffix."""

from __future__ import annotations

from pathlib import Path

from robodyn.errors import InputError

FORMATS = (".csv", ".parquet")


def format_of(path: str) -> str:
    """The table format of a path's suffix (.csv or .parquet)."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise InputError(f"{path}: unknown trajectory format '{suffix}'",
                         f"use {' or '.join(FORMATS)}")
    return suffix
