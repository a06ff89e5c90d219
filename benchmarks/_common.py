"""Helpers shared by the benchmark scripts: the corpus, timing whole processes, memory."""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import sysconfig
import time
from pathlib import Path


def corpus_dir() -> Path:
    """The robots/ folder of the example-robot-data package."""
    base = Path(sysconfig.get_paths()["purelib"])
    folder = base / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
    if not folder.is_dir():
        sys.exit("benchmarks need example-robot-data: pip install '.[test]'")
    return folder


def robodyn_executable() -> str:
    """The robodyn console script beside this interpreter (a pyenv shim adds its own cost)."""
    script = Path(sys.executable).parent / "robodyn"
    found = str(script) if script.exists() else shutil.which("robodyn")
    if found is None:
        sys.exit("robodyn is not installed: pip install .")
    return found


def installed_environment() -> dict[str, str]:
    """This environment as an installed package sees it: bytecode caches written and used
    (PYTHONDONTWRITEBYTECODE, set on some machines, would time compiling every module)."""
    return {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def run_process(argv: list[str], env: dict | None = None) -> tuple[float, float]:
    """Wall-clock seconds and peak resident memory [MB] of one run (which must succeed)."""
    start = time.perf_counter()
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL,
                               env=installed_environment() if env is None else env)
    _, status, usage = os.wait4(process.pid, 0)
    elapsed = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) not in (0, 1):
        sys.exit(f"benchmark command failed: {' '.join(argv)}")
    return elapsed, usage.ru_maxrss / 1024


def time_process(argv: list[str], repeats: int, env: dict | None = None) -> list[float]:
    """Wall-clock seconds of `repeats` runs of a command."""
    return [run_process(argv, env)[0] for _ in range(repeats)]


def median(values: list[float]) -> float:
    return statistics.median(values)


def interleaved(commands: dict[str, list[str]], repeats: int,
                env: dict | None = None) -> dict[str, list[tuple[float, float]]]:
    """Each command run `repeats` times, interleaved (so load affects all alike), after
    one unrecorded run of each (bytecode caches, page cache)."""
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in commands}
    for argv in commands.values():
        run_process(argv, env)
    for _ in range(repeats):
        for name, argv in commands.items():
            runs[name].append(run_process(argv, env))
    return runs
