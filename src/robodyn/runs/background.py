"""Reading ahead and writing behind in a thread, so a long run's stages overlap.

pyarrow parses and formats CSV with the GIL released, numpy copies large arrays with it
released, and Pinocchio computes a batch on its own threads: run side by side, reading
the next chunk, computing this one and writing the last one share the machine's cores.
Each stage is a `concurrent.futures.ThreadPoolExecutor` of one worker (so its calls run
in order) with at most `depth` futures outstanding, so memory stays bounded at any
length. An error in a stage reaches the caller as itself, in its place; a caller that
stops early (an error of its own, Ctrl-C) cancels what has not started and waits for
what has, so nothing runs on afterwards.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from types import TracebackType
from typing import TypeVar

T = TypeVar("T")
_END = object()


def read_ahead(items: Iterable[T], depth: int = 2) -> Iterator[T]:
    """`items`, produced in a background thread at most `depth` ahead of the caller.

    The items are produced in order, by one thread; an exception raised producing one is
    raised here, in its place.
    """
    source = iter(items)
    executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="robodyn-read-ahead")
    ahead: deque[Future] = deque(executor.submit(next, source, _END) for _ in range(depth))
    try:
        while True:
            item = ahead.popleft().result()  # the producer's exception, raised here
            if item is _END:
                return
            ahead.append(executor.submit(next, source, _END))
            yield item
    finally:
        executor.shutdown(wait=True, cancel_futures=True)
        close = getattr(source, "close", None)
        if close is not None:  # a generator: its own finally blocks run now, here
            close()


class WriteBehind:
    """Calls `write(*args)` in a background thread, in order, at most `depth` calls
    behind the caller; use as a context manager.

    `put` raises the error of a write that failed before it (the writes after a failed
    one are skipped); leaving the block waits for the writes still queued (when it ends
    with an error, they are dropped).
    """

    def __init__(self, write: Callable[..., None], depth: int = 2) -> None:
        self._write = write
        self._depth = depth
        self._pending: deque[Future] = deque()
        self._failed = self._stopped = False
        self._executor: ThreadPoolExecutor | None = None

    def _call(self, args: tuple[object, ...]) -> None:
        if self._failed or self._stopped:
            return
        try:
            self._write(*args)
        except BaseException:
            self._failed = True
            raise

    def __enter__(self) -> WriteBehind:
        self._executor = ThreadPoolExecutor(max_workers=1,
                                            thread_name_prefix="robodyn-write-behind")
        return self

    def put(self, *args: object) -> None:
        """Queue one call of `write`."""
        if self._stopped or self._executor is None:
            raise RuntimeError("the writer has stopped")
        while self._pending and (self._pending[0].done()
                                 or len(self._pending) >= self._depth):
            self._pending.popleft().result()  # a failed write's error, raised here
        self._pending.append(self._executor.submit(self._call, args))

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        assert self._executor is not None
        if kind is not None:
            self._stopped = True
            self._executor.shutdown(wait=True, cancel_futures=True)
            return
        try:
            while self._pending:
                self._pending.popleft().result()
        finally:
            self._stopped = True
            self._executor.shutdown(wait=True, cancel_futures=True)
