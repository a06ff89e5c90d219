"""xacro input: expansion by the `xacro` package in a sandboxed subprocess.

Stock xacro runs any Python a file hides in `${(lambda: …)()}` or `$(eval …)`, reads
any file (`xacro:include`, `xacro.load_yaml`) and environment variable, and can run for
ever (`${9**9**9}`). So `io.xacro_sandbox` runs in a child process started as
`python -E -s` with an environment of PATH and LANG only and these limits set before
xacro is imported: CPU time (the timeout + 1 s), address space 1 GiB, no file writes
(RLIMIT_FSIZE 0), 64 open files, no core dump; the parent kills it after the timeout +
2 s and caps its output. The child answers with the expanded XML and, for each element,
the xacro file and line that wrote it and the macro calls that produced it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robodyn.description import Location
from robodyn.errors import URDFError
from robodyn.io.packages import Sources

TIMEOUT = 10.0  # [s] of one expansion
MEMORY_BYTES = 1024**3
OUTPUT_CAP = 72 * 1024 * 1024  # the XML (≤ 64 MiB as a URDF) and its source map
_CODE = str(Path(__file__).resolve().parents[2])  # the folder holding robodyn/
_BOOTSTRAP = """
import json, resource, sys
request = json.loads(sys.stdin.readline())
cpu = int(request["timeout"]) + 1
resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
resource.setrlimit(resource.RLIMIT_AS, (request["memory"], request["memory"]))
resource.setrlimit(resource.RLIMIT_FSIZE, (0, 0))
resource.setrlimit(resource.RLIMIT_NOFILE, (64, 64))
resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
sys.path.insert(0, request["code"])
sys.setrecursionlimit(4000)
from robodyn.io.xacro_sandbox import main
main(request)
"""
_SIGNALS = {9: "killed (CPU time limit)", 24: "CPU time limit exceeded",
            25: "it tried to write a file"}


def is_xacro(path: Path) -> bool:
    """Whether a file is xacro input by its name (`robot.urdf.xacro`, `robot.xacro`)."""
    return path.name.lower().endswith(".xacro")


@dataclass(frozen=True)
class Expansion:
    """A xacro file expanded.

    Attributes:
        text: the URDF text.
        sources: where each element of `text` was written, in document order (None
            where unknown).
        files: every file read, as shown to the user.
        warnings: what xacro warned about.
    """

    text: str
    sources: tuple[Location | None, ...]
    files: tuple[str, ...]
    warnings: tuple[str, ...]


def expand_xacro(path: Path, shown: str, sources: Sources,
                 timeout: float = TIMEOUT) -> Expansion:
    """Expand a xacro file in the sandbox.

    Args:
        path: the file; shown: its name as the user gave it (for messages).
        sources: xacro arguments and package folders.
        timeout: wall-clock limit [s].

    Raises:
        URDFError: rule S010, one line, at the xacro file and line where known.
    """
    request = {"path": str(path.resolve()), "args": dict(sources.xacro_args),
               "package_paths": dict(sources.package_paths),
               "ros_package_path": list(sources.ros_package_path), "timeout": timeout,
               "memory": MEMORY_BYTES, "code": _CODE}
    answer = _run(request, shown, timeout)
    show = _Display(path, shown)
    if "error" in answer:
        calls = tuple((show(f), n, m) for f, n, m in answer.get("calls") or ())
        file = show(answer["file"]) if answer.get("file") else shown
        raise URDFError(shown, answer.get("line"), show.text(answer["error"]),
                        _hint(answer["error"]), rule="S010",
                        file=None if file == shown else file, line_kind="xacro-source",
                        calls=calls)
    files = [show(f) for f in answer["files"]]
    located = tuple(None if s is None else Location(
        files[s[0]], s[1], "xacro-source", tuple((files[f], n, m) for f, n, m in s[2]))
        for s in answer["sources"])
    return Expansion(answer["xml"], located, tuple(show(f) for f in answer["read"]),
                     tuple(show.text(w) for w in answer["warnings"]))


def _run(request: dict[str, Any], shown: str, timeout: float) -> dict[str, Any]:
    """The child's JSON answer; its crashes, kills and timeouts as S010 errors."""
    environment = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "LANG": "C.UTF-8"}
    try:
        process = subprocess.run(
            [sys.executable, "-E", "-s", "-c", _BOOTSTRAP], input=json.dumps(request) + "\n",
            capture_output=True, text=True, timeout=timeout + 2, env=environment,
            cwd=str(Path(request["path"]).parent))
    except subprocess.TimeoutExpired:
        raise URDFError(shown, None, f"xacro expansion timed out after {timeout:g} s "
                        "(a runaway macro?)", rule="S010") from None
    if len(process.stdout) > OUTPUT_CAP:
        raise URDFError(shown, None, f"xacro expansion larger than {OUTPUT_CAP} bytes",
                        rule="S010")
    if process.returncode != 0 or not process.stdout:
        signal = -process.returncode if process.returncode < 0 else 0
        why = _SIGNALS.get(signal, f"exit code {process.returncode}")
        last = (process.stderr.strip().splitlines() or [""])[-1][:200]
        if "MemoryError" in last:
            why, last = "out of memory", ""
        raise URDFError(shown, None, f"xacro expansion failed: {why}"
                        + (f" ({last})" if last else ""), rule="S010")
    return json.loads(process.stdout)


def _hint(message: str) -> str | None:
    """What to do about the usual failures."""
    if "not found" in message and "package '" in message:
        return "give --package-path NAME=DIR, or set ROS_PACKAGE_PATH"
    if "refused: outside" in message:
        return "only the file's folder, its package and the package paths are read"
    return None


class _Display:
    """Absolute paths from the child as the user sees them: the robot file as named,
    files inside the working folder relative to it, others absolute."""

    def __init__(self, top: Path, shown: str) -> None:
        self.top, self.shown, self.cwd = str(top.resolve()), shown, Path.cwd().resolve()

    def __call__(self, file: str) -> str:
        if file == self.top:
            return self.shown
        try:
            return str(Path(file).relative_to(self.cwd))
        except ValueError:
            return file

    def text(self, message: str) -> str:
        """A message with the working folder's prefix dropped from the paths it names."""
        return message.replace(self.top, self.shown).replace(f"{self.cwd}{os.sep}", "")
