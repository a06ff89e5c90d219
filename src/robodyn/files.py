"""Writing output files atomically: a reader never sees a partial file."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

from robodyn.errors import InputError


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[str]:
    """Yield a temporary path beside `path`; on success it replaces `path`, else vanishes.

    Raises:
        InputError: the folder does not exist or cannot be written.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    try:
        handle, temporary = tempfile.mkstemp(dir=folder, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as exc:
        raise InputError(f"{path}: cannot write here: {exc.strerror}") from exc
    os.close(handle)
    try:
        yield temporary
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise


def write_text(path: str | Path, text: str) -> None:
    """Write text to `path` atomically."""
    write_with(path, lambda temporary: Path(temporary).write_text(text, encoding="utf-8"))


def write_with(path: str | Path, writer: Callable[[str], object]) -> None:
    """Let `writer` fill a temporary path, then move it onto `path` atomically."""
    with atomic_path(path) as temporary:
        try:
            writer(temporary)
        except OSError as exc:
            raise InputError(f"{path}: cannot write: {exc.strerror}") from exc
