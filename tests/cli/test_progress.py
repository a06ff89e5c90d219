"""The progress line: shown on a terminal once a job has run 2 s, never for a shorter one."""

from __future__ import annotations

import sys

import pytest

from robodyn.cli import progress
from robodyn.render import text


class _Bar:
    """rich's Progress as far as delayed_progress uses it, recording the calls."""

    def __init__(self, **_: object) -> None:
        self.calls: list[tuple] = []
        _Bar.made.append(self)

    made: list[_Bar] = []  # noqa: RUF012

    def add_task(self, description: str, total: object) -> int:
        self.calls.append(("task", description))
        return 0

    def update(self, task: int, completed: int, total: int) -> None:
        self.calls.append(("update", completed, total))

    def start(self) -> None:
        self.calls.append(("start",))

    def stop(self) -> None:
        self.calls.append(("stop",))


class _Timer:
    """threading.Timer that fires only when the test says so."""

    made: list[_Timer] = []  # noqa: RUF012

    def __init__(self, delay: float, function) -> None:  # type: ignore[no-untyped-def]
        self.delay, self.function, self.cancelled = delay, function, False
        _Timer.made.append(self)

    def start(self) -> None:
        pass

    def cancel(self) -> None:
        self.cancelled = True


@pytest.fixture
def fakes(monkeypatch):  # type: ignore[no-untyped-def]
    """rich's Progress and threading's Timer replaced by recorders."""
    import threading

    import rich.progress

    _Bar.made.clear()
    _Timer.made.clear()
    monkeypatch.setattr(rich.progress, "Progress", _Bar)
    monkeypatch.setattr(threading, "Timer", _Timer)


def test_a_job_longer_than_the_delay_shows_its_progress(fakes):
    """The timer firing inside the block starts the line; updates reach it; it stops."""
    with text.delayed_progress("simulate", 2.0) as update:
        update(10, 100)
        _Timer.made[0].function()
        update(50, 100)
    assert _Timer.made[0].delay == 2.0
    assert _Bar.made[0].calls == [("task", "simulate"), ("update", 10, 100), ("start",),
                                  ("update", 50, 100), ("stop",)]


def test_a_job_shorter_than_the_delay_shows_nothing(fakes):
    """A block that ends before the timer never starts the line, and cancels the timer;
    a timer firing late does not start it either."""
    with text.delayed_progress("checking", 2.0) as update:
        update(1, 3)
    timer = _Timer.made[0]
    assert timer.cancelled
    timer.function()
    assert ("start",) not in _Bar.made[0].calls


def test_no_progress_line_when_stderr_is_not_a_terminal(monkeypatch):
    """progress_bar yields None off a terminal (pipes and CI logs stay clean)."""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False, raising=False)
    with progress.progress_bar("report") as bar:
        assert bar is None


def test_counted_turns_items_finished_into_done_of_total():
    """counted: advance(1) per file becomes update(done, total)."""
    seen: list[tuple[int, int]] = []
    advance = progress.counted(lambda done, total: seen.append((done, total)), 3)
    assert advance is not None
    for _ in range(3):
        advance(1)
    assert seen == [(1, 3), (2, 3), (3, 3)]
    assert progress.counted(None, 3) is None


def test_report_tells_its_stages(tmp_path):
    """report calls on_progress after the check and after writing the page."""
    from robodyn.reports.robot_report import report

    seen: list[tuple[int, int]] = []
    report("two_link_arm", str(tmp_path / "r.md"), samples=4,
           on_progress=lambda done, total: seen.append((done, total)))
    assert seen == [(1, 2), (2, 2)]
