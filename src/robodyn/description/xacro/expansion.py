"""xacro input: expansion by the `xacro` package in a sandboxed subprocess.

Stock xacro runs any Python a file hides in `${(lambda: …)()}` or `$(eval …)`, reads
any file (`xacro:include`, `xacro.load_yaml`) and environment variable, and can run for
ever (`${9**9**9}`). So `description.xacro.sandbox` runs in a child process started as
`python -I` (isolated: no script or working folder on sys.path, no PYTHON* variables,
no user site) with an empty environment, in a fresh empty temporary folder, so no
module in the robot's package or the user's folder can shadow one the child imports.
Its first statement sets the limits, before any other import: CPU time (the timeout +
1 s), address space 1 GiB, no file writes (RLIMIT_FSIZE 0), 64 open files, no core
dump. It then puts the folder holding robodyn/ first on sys.path and imports the
installed `xacro`. The parent kills it after the timeout + 2 s and caps its output. The
child answers with the expanded XML and, for each element, the xacro file and line that
wrote it and the macro calls that produced it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

from robodyn.description.packages import Sources, real
from robodyn.description.records import Location
from robodyn.errors import URDFError
from robodyn.files import note_read

if TYPE_CHECKING:
    from robodyn.description.xacro.wire import Answer, Request

TIMEOUT = 10.0  # [s] of one expansion
MEMORY_BYTES = 1024**3
OUTPUT_CAP = 72 * 1024 * 1024  # the XML (≤ 64 MiB as a URDF) and its source map
_BOOTSTRAP = """
import resource, sys
cpu, memory = int(sys.argv[1]), int(sys.argv[2])
resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
resource.setrlimit(resource.RLIMIT_FSIZE, (0, 0))
resource.setrlimit(resource.RLIMIT_NOFILE, (64, 64))
resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
import json
request = json.loads(sys.stdin.readline())
if request["code"] not in sys.path:
    sys.path.insert(0, request["code"])
sys.setrecursionlimit(4000)
from robodyn.description.xacro.sandbox import main
main(request)
"""
_SIGNALS = {9: "killed (CPU time limit)", 24: "CPU time limit exceeded",
            25: "it tried to write a file"}


class Expansion(NamedTuple):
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
    code = str(Path(__file__).resolve().parents[3])  # the folder holding robodyn/
    request: Request = {"path": str(real(path)), "args": dict(sources.xacro_args),
               "package_paths": dict(sources.package_paths),
               "ros_package_path": [os.path.abspath(d) for d in sources.ros_package_path],
               "timeout": timeout,
               "memory": MEMORY_BYTES, "code": code}
    answer = _run(request, shown, timeout)
    show = _Display(path, shown)
    if "error" in answer:
        calls = tuple((show(f), n, m) for f, n, m in answer.get("calls") or ())
        file = show(named) if (named := answer.get("file")) else shown
        raise URDFError(shown, answer.get("line"), show.text(answer["error"]),
                        _hint(answer["error"]), rule="S010",
                        file=None if file == shown else file, line_kind="xacro-source",
                        calls=calls)
    for read in (*answer["files"], *answer["read"]):  # absolute: no output may replace them
        note_read(read)
    files = [show(f) for f in answer["files"]]
    located = tuple(None if s is None else Location(
        files[s[0]], s[1], "xacro-source", tuple((files[f], n, m) for f, n, m in s[2]))
        for s in answer["sources"])
    return Expansion(answer["xml"], located, tuple(show(f) for f in answer["read"]),
                     tuple(show.text(w) for w in answer["warnings"]))


def _run(request: Request, shown: str, timeout: float) -> Answer:
    """The child's JSON answer; its crashes, kills and timeouts as S010 errors."""
    command = [sys.executable, "-I", "-B", "-X", "utf8", "-c", _BOOTSTRAP,
               str(int(timeout) + 1), str(request["memory"])]
    try:
        with tempfile.TemporaryDirectory(prefix="robodyn-xacro-") as empty:
            process = subprocess.run(
                command, input=json.dumps(request) + "\n", capture_output=True, text=True,
                timeout=timeout + 2, env={}, cwd=empty)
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
        self.top, self.shown, self.cwd = str(real(top)), shown, real(Path.cwd())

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
