"""Reading ahead and writing behind in threads, so a long run's stages overlap.

pyarrow parses and formats CSV with the GIL released, numpy copies large arrays with it
released, and Pinocchio computes a batch on its own threads: run side by side, reading
the next chunk, computing this one and writing the last one share the machine's cores.
The queues between the stages are bounded, so memory stays bounded at any length. An
error in a stage reaches the caller as itself; a caller that stops early (an error of
its own, Ctrl-C) stops the stage and waits for it, so nothing runs on afterwards.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable, Iterable, Iterator
from typing import Any, TypeVar

T = TypeVar("T")
_END = object()
_POLL = 0.05  # [s] how often a blocked stage looks whether it should stop


def _put(box: queue.Queue, item: Any, stop: threading.Event) -> bool:
    """Put an item unless told to stop first; whether it was put."""
    while not stop.is_set():
        try:
            box.put(item, timeout=_POLL)
            return True
        except queue.Full:
            continue
    return False


def read_ahead(items: Iterable[T], depth: int = 2) -> Iterator[T]:
    """`items`, produced in a background thread at most `depth` ahead of the caller.

    The items are produced in order, by one thread; an exception raised producing one is
    raised here, in its place.
    """
    box: queue.Queue = queue.Queue(maxsize=depth)
    stop = threading.Event()
    source = iter(items)

    def produce() -> None:
        try:
            for item in source:
                if not _put(box, (item, None), stop):
                    return
        except BaseException as exc:  # handed to the caller, raised there
            _put(box, (_END, exc), stop)
            return
        _put(box, (_END, None), stop)

    thread = threading.Thread(target=produce, name="robodyn-read-ahead", daemon=True)
    thread.start()
    try:
        while True:
            item, error = box.get()
            if item is _END:
                if error is not None:
                    raise error
                return
            yield item
    finally:
        stop.set()
        thread.join()
        close = getattr(source, "close", None)
        if close is not None:  # a generator: its own finally blocks run now, here
            close()


class WriteBehind:
    """Calls `write(*args)` in a background thread, in order, at most `depth` calls
    behind the caller; use as a context manager.

    `put` raises the error of a write that failed before it; leaving the block waits for
    the writes still queued (when it ends with an error, they are dropped).
    """

    def __init__(self, write: Callable[..., None], depth: int = 2) -> None:
        self._write = write
        self._box: queue.Queue = queue.Queue(maxsize=depth)
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._consume, name="robodyn-write-behind",
                                        daemon=True)

    def _consume(self) -> None:
        while True:
            try:
                args = self._box.get(timeout=_POLL)
            except queue.Empty:
                if self._stop.is_set():
                    return
                continue
            if args is _END:
                return
            if self._error is None and not self._stop.is_set():
                try:
                    self._write(*args)
                except BaseException as exc:  # handed to the caller, raised there
                    self._error = exc

    def __enter__(self) -> WriteBehind:
        self._thread.start()
        return self

    def put(self, *args: Any) -> None:
        """Queue one call of `write`."""
        if self._error is not None:
            raise self._error
        if not _put(self._box, args, self._stop):
            raise RuntimeError("the writer has stopped")

    def __exit__(self, kind: Any, error: Any, trace: Any) -> None:
        if kind is None:
            _put(self._box, _END, self._stop)
        else:
            self._stop.set()
        self._thread.join()
        if kind is None and self._error is not None:
            raise self._error
