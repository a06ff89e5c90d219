"""`check --jobs`' worker side, in this process (tests/checks/test_jobs.py forks real
workers): folders grouped largest first, results pickled or left to the parent, and the
collation of `in_workers` with a thread pool standing in for the process pool."""

from __future__ import annotations

import concurrent.futures as futures
import os
import pickle
import threading
from pathlib import Path

import pytest

from robodyn.checks import workers as W
from robodyn.checks.options import CheckOptions
from robodyn.files import note_read
from robodyn.findings import FileResult, Finding, Severity


def _write(path: Path, size: int) -> str:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"x" * size)
    return str(path)


def _result(path: str, options: CheckOptions) -> FileResult:
    """A check that reports one info finding per file, naming the sample count."""
    return FileResult(path, [Finding(path, "S007", Severity.INFO, None,
                                     f"samples {options.samples}")])


def test_paths_are_grouped_by_folder_largest_folder_first(tmp_path):
    """Files of one folder form one group (a relative and an absolute name of the same
    folder too), indices in the given order; groups by total bytes, largest first; a
    file that cannot be looked up weighs nothing."""
    a1 = _write(tmp_path / "a" / "one.urdf", 30)
    b1 = _write(tmp_path / "b" / "big.urdf", 100)
    a2 = os.path.relpath(_write(tmp_path / "a" / "two.urdf", 30))  # cwd is tmp_path
    missing = str(tmp_path / "c" / "gone.urdf")
    assert W._groups([a1, missing, b1, a2]) == [[2], [0, 3], [1]]
    assert W._size(b1) == 100 and W._size(missing) == 0
    assert W._groups([]) == []


def test_a_result_is_pickled_with_the_files_read(tmp_path):
    """The worker's result comes back pickled, equal to the check's, carrying the files
    this process has read."""
    urdf = _write(tmp_path / "r.urdf", 5)
    note_read(urdf)
    packed = W._packed(_result, urdf, CheckOptions(samples=3))
    assert packed is not None
    result = pickle.loads(packed)
    assert result.findings == _result(urdf, CheckOptions(samples=3)).findings
    assert urdf in result.read


def test_a_failing_or_unpicklable_check_leaves_the_file_to_the_parent():
    """A check that raises, or whose result cannot be pickled, gives None (the parent
    then checks the file itself and reports what happens as serial would)."""
    def failing(path: str, options: CheckOptions) -> FileResult:
        raise RuntimeError("boom")

    def unpicklable(path: str, options: CheckOptions) -> FileResult:
        return FileResult(path, [], {"callback": lambda: None})

    assert W._packed(failing, "r.urdf", CheckOptions()) is None
    assert W._packed(unpicklable, "r.urdf", CheckOptions()) is None


def test_a_worker_checks_its_group_with_one_thread(monkeypatch):
    """`_check_in_worker` checks the files of its group from the inherited work, each
    paired with its index, after limiting BLAS to one thread."""
    threads: list[int] = []
    monkeypatch.setattr(W, "limit_threads", threads.append)
    monkeypatch.setattr(W, "_WORK", (["a.urdf", "b.urdf", "c.urdf"], CheckOptions(), _result))
    done = W._check_in_worker([2, 0])
    assert threads == [1] and [index for index, _ in done] == [2, 0]
    assert [pickle.loads(p).path for _, p in done] == ["c.urdf", "a.urdf"]  # type: ignore[arg-type]


class _ThreadPool(futures.ThreadPoolExecutor):
    """The process pool's interface over threads (which share `_WORK` as forks would)."""

    def __init__(self, jobs: int, mp_context=None) -> None:  # type: ignore[no-untyped-def]
        super().__init__(jobs)


def test_results_are_collated_in_order_with_none_where_a_worker_failed(monkeypatch):
    """Each result lands at its file's index, None where the check failed; progress
    counts the results received only (the parent counts a file it checks again); the
    work is cleared afterwards; the check itself (a closure) is inherited, not pickled."""
    monkeypatch.setattr(futures, "ProcessPoolExecutor", _ThreadPool)
    monkeypatch.setattr(W, "limit_threads", lambda n: None)
    lock = threading.Lock()

    def check(path: str, options: CheckOptions) -> FileResult:
        with lock:
            if "bad" in path:
                raise ValueError(path)
        return _result(path, options)

    progress: list[int] = []
    paths = ["x/one.urdf", "y/bad.urdf", "x/two.urdf"]
    results = W.in_workers(paths, CheckOptions(samples=7), 2, progress.append, check)
    assert [r.path if r else None for r in results] == ["x/one.urdf", None, "x/two.urdf"]
    assert results[0] is not None and results[0].findings[0].message == "samples 7"
    assert progress == [1, 1] and W._WORK is None


def test_each_file_is_counted_once_when_the_parent_checks_it_again(monkeypatch):
    """Through the runner: a file whose worker failed is checked by the parent, and the
    progress count ends at the number of files, not past it."""
    from robodyn.checks import runner

    monkeypatch.setattr(futures, "ProcessPoolExecutor", _ThreadPool)
    monkeypatch.setattr(W, "limit_threads", lambda n: None)

    def check(path: str, options: CheckOptions) -> FileResult:
        if "bad" in path and threading.current_thread() is not threading.main_thread():
            raise ValueError(path)
        return _result(path, options)

    monkeypatch.setattr(runner, "check_file_result", check)
    progress: list[int] = []
    paths = ["x/one.urdf", "y/bad.urdf", "z/two.urdf"]
    results = runner._results(paths, CheckOptions(jobs=2), progress.append)
    assert [r.path for r in results] == paths
    assert sum(progress) == len(paths)


def test_a_broken_pool_leaves_every_file_to_the_parent(monkeypatch):
    """A pool whose workers died gives None for every file not yet returned, and the work
    is cleared."""
    class Broken(_ThreadPool):
        def submit(self, *args, **kwargs):  # type: ignore[no-untyped-def]
            raise futures.process.BrokenProcessPool("a worker died")

    monkeypatch.setattr(futures, "ProcessPoolExecutor", Broken)
    assert W.in_workers(["a.urdf", "b.urdf"], CheckOptions(), 2, lambda n: None,
                        _result) == [None, None]
    assert W._WORK is None


@pytest.mark.parametrize("bad", [b"", b"not a pickle"])
def test_an_empty_or_unreadable_packet_is_skipped(monkeypatch, bad):
    """A worker answer that is empty or does not unpickle leaves that file to the
    parent, without counting progress."""
    monkeypatch.setattr(futures, "ProcessPoolExecutor", _ThreadPool)
    monkeypatch.setattr(W, "_check_in_worker", lambda group: [(i, bad) for i in group])
    progress: list[int] = []
    assert W.in_workers(["a.urdf"], CheckOptions(), 2, progress.append, _result) == [None]
    assert progress == []
