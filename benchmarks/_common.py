"""Helpers shared by the benchmark scripts: the corpus, and timing whole processes."""

from __future__ import annotations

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


def time_process(argv: list[str], repeats: int, env: dict | None = None) -> list[float]:
    """Wall-clock seconds of `repeats` runs of a command (which must succeed)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, env=env)
        times.append(time.perf_counter() - start)
    return times


def median(values: list[float]) -> float:
    return statistics.median(values)
