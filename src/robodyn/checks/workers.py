"""`check --jobs`: files checked in forked worker processes, results pickled back.

Imported only when several files are checked by several jobs (`runner._results`):
multiprocessing and concurrent.futures cost start-up time a one-file check never needs.
"""

from __future__ import annotations

import concurrent.futures as futures
import multiprocessing
import os
import pickle
from collections.abc import Callable

from robodyn.checks.options import CheckOptions
from robodyn.dynamics.batch import limit_threads
from robodyn.files import files_read
from robodyn.findings import FileResult

Check = Callable[[str, CheckOptions], FileResult]

_WORK: tuple[list[str], CheckOptions, Check] | None = None  # what forked workers check


def in_workers(paths: list[str], options: CheckOptions, jobs: int,
               progress: Callable[[int], None], check: Check) -> list[FileResult | None]:
    """Results of `check` from forked workers (None where a worker could not give one).

    A worker takes a folder's files together (robot variants share their meshes, which
    it then reads once), the largest folders first.
    """
    global _WORK
    results: list[FileResult | None] = [None] * len(paths)
    _WORK = (paths, options, check)  # inherited by the forked workers, not pickled to them
    try:
        context = multiprocessing.get_context("fork")
        with futures.ProcessPoolExecutor(jobs, mp_context=context) as pool:
            pending = [pool.submit(_check_in_worker, group) for group in _groups(paths)]
            for done in futures.as_completed(pending):
                for index, packed in done.result() if done.exception() is None else ():
                    if not packed:  # checked here instead, and counted then
                        continue
                    try:
                        results[index] = pickle.loads(packed)
                    except Exception:  # checked here instead
                        continue
                    progress(1)
    except futures.process.BrokenProcessPool:
        pass  # a worker died: what it left is checked here
    finally:
        _WORK = None
    return results


def _groups(paths: list[str]) -> list[list[int]]:
    """Indices of `paths` by folder, the largest folders (in bytes) first."""
    folders: dict[str, list[int]] = {}
    for index, path in enumerate(paths):
        folders.setdefault(os.path.dirname(os.path.abspath(path)), []).append(index)
    return sorted(folders.values(), key=lambda group: -sum(_size(paths[i]) for i in group))


def _check_in_worker(group: list[int]) -> list[tuple[int, bytes | None]]:
    """In a worker: each file's result, pickled (None where it cannot be; the parent
    then checks that file itself)."""
    assert _WORK is not None
    paths, options, check = _WORK
    limit_threads(1)
    return [(index, _packed(check, paths[index], options)) for index in group]


def _packed(check: Check, path: str, options: CheckOptions) -> bytes | None:
    try:
        result = check(path, options)
        result.read = tuple(files_read())
        return pickle.dumps(result)
    except Exception:  # the parent repeats it, and reports it as serial would
        return None


def _size(path: str) -> int:
    try:
        return os.stat(path).st_size
    except OSError:
        return 0
