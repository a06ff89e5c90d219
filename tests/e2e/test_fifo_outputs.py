"""Outputs into a FIFO: refused at once when nothing reads it, written when a reader waits."""

from __future__ import annotations

import os
import subprocess
import sys
import threading

import pytest

from support import ROOT


def robodyn(*args: str, cwd: str) -> subprocess.CompletedProcess:
    """The CLI in a child process, with a generous hang guard (never a timing check)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    return subprocess.run([sys.executable, "-m", "robodyn", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("args", [["gravity", "ir6", "--q", "0 0 0 0 0 0", "--format", "json"],
                                  ["check", "ir6", "--format", "json"]])
def test_a_fifo_nothing_reads_is_an_error_not_a_hang(tmp_path, args):
    """-o FIFO with no reader: exit 3 in one `Error:` line naming the FIFO."""
    fifo = tmp_path / "out.json"
    os.mkfifo(fifo)
    result = robodyn(*args, "-o", str(fifo), cwd=str(tmp_path))
    assert result.returncode == 3, result.stderr
    assert result.stderr.startswith(f"Error: {fifo}: a FIFO that nothing reads")
    assert len(result.stderr.strip().splitlines()) == 1


def test_a_fifo_with_a_reader_gets_the_output(tmp_path):
    """With a reader waiting, -o FIFO delivers the whole output and stays a FIFO."""
    fifo = tmp_path / "out.json"
    os.mkfifo(fifo)
    received: list[str] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()))
    reader.start()
    result = robodyn("gravity", "ir6", "--q", "0 0 0 0 0 0", "-o", str(fifo),
                     cwd=str(tmp_path))
    reader.join(timeout=300)
    assert result.returncode == 0, result.stderr
    assert '"command": "gravity"' in received[0] and fifo.is_fifo()
