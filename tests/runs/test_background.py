"""Reading ahead and writing behind (concurrent.futures): order, errors and early stops."""

from __future__ import annotations

import threading
import time

import pytest

from robodyn.runs.background import WriteBehind, read_ahead


def test_items_arrive_in_order_from_another_thread():
    """The items arrive in order, all produced by one other thread."""
    threads = set()

    def produce():
        for i in range(100):
            threads.add(threading.current_thread().name)
            yield i

    assert list(read_ahead(produce(), depth=3)) == list(range(100))
    assert len(threads) == 1 and threads.pop().startswith("robodyn-read-ahead")


def test_an_error_producing_an_item_is_raised_in_its_place():
    """A producer's exception is raised after the items before it."""
    def produce():
        yield 1
        yield 2
        raise ValueError("row 3 is bad")

    got = []
    with pytest.raises(ValueError, match="row 3 is bad"):
        for item in read_ahead(produce()):
            got.append(item)
    assert got == [1, 2]


def test_stopping_early_stops_the_producer_and_closes_it():
    """Closing the reader stops the producer, closes it and ends its thread."""
    produced, closed = [], []

    def produce():
        try:
            for i in range(10_000):
                produced.append(i)
                yield i
        finally:
            closed.append(True)

    items = read_ahead(produce(), depth=2)
    assert next(items) == 0
    items.close()
    assert closed == [True] and len(produced) <= 5
    assert not any(t.name.startswith("robodyn-read-ahead") for t in threading.enumerate())


def test_writes_happen_in_order_and_all_before_the_block_ends():
    """Every write runs, in order, before the block ends."""
    written = []

    def write(value):
        time.sleep(0.001)
        written.append(value)

    with WriteBehind(write, depth=2) as behind:
        for i in range(50):
            behind.put(i)
    assert written == list(range(50))


def test_a_failed_write_is_raised_to_the_caller():
    """A write's error reaches the caller."""
    def write(value):
        if value == 3:
            raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"), WriteBehind(write) as behind:
        for i in range(100):
            behind.put(i)
            time.sleep(0.002)


def test_an_error_in_the_block_drops_the_queued_writes():
    """An error in the block drops the writes not yet started."""
    written = []
    gate = threading.Event()

    def write(value):
        gate.wait(1)
        written.append(value)

    with pytest.raises(KeyError), WriteBehind(write, depth=4) as behind:
        for i in range(4):
            behind.put(i)
        raise KeyError("stop")
    gate.set()
    assert len(written) <= 1


def test_the_writes_after_a_failed_one_are_skipped_and_its_error_raised_once():
    """After a failed write no later one runs, and the block raises that error."""
    written = []

    def write(value):
        if value == 2:
            raise OSError("disk full")
        written.append(value)

    with pytest.raises(OSError, match="disk full"), WriteBehind(write, depth=8) as behind:
        for i in range(6):
            behind.put(i)
    assert written == [0, 1]
    assert not any(t.name.startswith("robodyn-write-behind") for t in threading.enumerate())
