"""urdfdom's words: what the C parser inside Pinocchio writes to stderr, captured."""

from __future__ import annotations

import contextlib
import os
import re
import sys
from collections.abc import Iterator
from typing import IO


def _urdfdom_words(text: str) -> str:
    """urdfdom's error lines without their source locations, joined with '; '."""
    text = re.sub(r"\s+at line \d+ in \S+", "", text)
    parts = [re.sub(r"^Error:\s*", "", part.strip()) for part in text.splitlines()]
    return "; ".join(part for part in parts if part)


class _Captured:
    """What a C library wrote to stderr while captured."""

    def __init__(self) -> None:
        self.text = ""

    def read(self) -> str:
        return self.text


@contextlib.contextmanager
def captured_stderr() -> Iterator[_Captured]:
    """Capture what C code (urdfdom inside Pinocchio) writes to file descriptor 2.

    Errors reach the user as one robodyn line, with urdfdom's words in it.
    """
    captured = _Captured()
    sys.stderr.flush()
    saved = os.dup(2)
    with _sink() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield captured
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            captured.text = sink.read(65536).decode("utf-8", "replace")



def _sink() -> IO[bytes]:
    """An anonymous file in memory (Linux), or a temporary file elsewhere."""
    if hasattr(os, "memfd_create"):
        return open(os.memfd_create("robodyn-stderr"), "w+b")
    import tempfile  # dispatch point: costs start-up time where memfd serves

    return tempfile.TemporaryFile()
