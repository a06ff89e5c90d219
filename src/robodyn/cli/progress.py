"""The progress line of a long job (check, report, simulate, τ(t)) on a terminal's stderr.

Its own module, apart from `output.py`: a one-off calculation never shows one, and its
renderer (`render.text`, with rich) stays out of that command's start-up.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator

from robodyn.render.text import delayed_progress

PROGRESS_DELAY = 2.0  # [s]: a job that takes longer shows a progress line on a terminal


@contextlib.contextmanager
def progress_bar(description: str, delay: float = PROGRESS_DELAY
                 ) -> Iterator[Callable[[int, int], None] | None]:
    """A callback `(done, total)` for a progress line on a terminal's stderr, which
    appears once the job has run `delay` seconds (a shorter job shows none); None when
    stderr is not a terminal."""
    if not sys.stderr.isatty():
        yield None
        return
    with delayed_progress(description, delay) as update:
        yield update


def counted(update: Callable[[int, int], None] | None, total: int
            ) -> Callable[[int], None] | None:
    """A callback `advance(count)` (items finished) feeding `update(done, total)`."""
    if update is None:
        return None
    done = [0]

    def advance(count: int) -> None:
        done[0] += count
        update(done[0], total)

    return advance
