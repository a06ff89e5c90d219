"""The formats of runs: the table formats of trajectories and τ(t) files, chosen by the
file's suffix, and what names a bag (read by `runs.bags`)."""

from __future__ import annotations

from pathlib import Path
from typing import BinaryIO

from robodyn.errors import InputError

FORMATS = (".csv", ".parquet")
BAG_SUFFIXES = (".mcap", ".db3", ".bag")


def format_of(path: str) -> str:
    """The table format of a path's suffix (.csv or .parquet)."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise InputError(f"{path}: unknown trajectory format '{suffix}'",
                         f"use {' or '.join(FORMATS)}")
    return suffix


def is_bag(path: str) -> bool:
    """Whether a trajectory path names a bag (a folder, or a .mcap/.db3/.bag file)."""
    target = Path(path)
    return target.is_dir() or target.suffix.lower() in BAG_SUFFIXES or (
        target.name == "metadata.yaml")


def arrow_source(path: str) -> str | BinaryIO:
    """What pyarrow's readers take for `path`: the path itself, or, for a name that is not
    UTF-8 (bytes the system gave as surrogates, which pyarrow cannot encode), the file
    opened for reading."""
    try:
        path.encode()
    except UnicodeEncodeError:
        return open(path, "rb")  # pyarrow reads from it after this returns
    return path
