"""Run files that are not regular files or that expand without bound are refused at once."""

from __future__ import annotations

import contextlib
import os
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli
from robodyn.errors import InputError
from robodyn.runs.bags import read_bag

from bag_support import bag_path, write_joint_state_bag

NAMES = ["joint1", "joint2"]


def one_error(*args: str) -> str:
    """The one `Error:` line of a command that must exit 3."""
    result = CliRunner().invoke(cli, list(args))
    assert result.exit_code == 3, (result.exit_code, result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: "), result.stderr
    return lines[0]


@pytest.fixture
def fifo() -> Iterator[Callable[[Path], Path]]:
    """A FIFO whose writer end is opened (and closed at once) by a helper thread, so a
    reader that opens it gets end of file instead of blocking; unblocked at the end."""
    made: list[Path] = []

    def make(path: Path) -> Path:
        os.mkfifo(path)
        made.append(path)

        def writer() -> None:
            os.close(os.open(path, os.O_WRONLY))
        threading.Thread(target=writer, daemon=True).start()
        return path
    yield make
    for path in made:  # release a writer nobody read from
        with contextlib.suppress(OSError):
            os.close(os.open(path, os.O_RDONLY | os.O_NONBLOCK))


def small_bag(folder: Path, kind: str) -> Path:
    """A two-joint bag of 5 samples of `kind`."""
    t = np.arange(5) * 0.01
    return write_joint_state_bag(bag_path(folder, kind), kind, t, NAMES,
                                 np.zeros((5, 2)) + t[:, None])


@pytest.mark.parametrize("name", ["run.bag", "run.mcap", "run.db3"])
def test_fifo_named_as_a_bag_is_refused(tmp_path, fifo, name):
    """A FIFO named .bag/.mcap/.db3 is refused as not a regular file (it hung forever)."""
    path = fifo(tmp_path / name)
    with pytest.raises(InputError, match="not a regular file"):
        read_bag(str(path), NAMES)


@pytest.mark.parametrize(("name", "device"), [  # /dev/zero as .bag: read without end
    ("run.bag", "/dev/null"), ("run.mcap", "/dev/null"), ("run.db3", "/dev/null"),
    ("run.mcap", "/dev/zero"), ("run.db3", "/dev/zero")])
def test_device_link_named_as_a_bag_is_refused(tmp_path, name, device):
    """A symlink to a device is refused after resolving it (/dev/zero read without end)."""
    path = tmp_path / name
    path.symlink_to(device)
    with pytest.raises(InputError, match="not a regular file"):
        read_bag(str(path), NAMES)


@pytest.mark.parametrize("kind", ["mcap", "sqlite3"])
def test_rosbag2_folder_whose_storage_file_is_a_fifo_is_refused(tmp_path, fifo, kind):
    """A rosbag2 folder whose listed storage file is a FIFO is refused, naming it."""
    folder = small_bag(tmp_path, kind)
    storage = next(p for p in folder.iterdir() if p.suffix in (".mcap", ".db3"))
    storage.unlink()
    fifo(storage)
    with pytest.raises(InputError, match="not a regular file") as caught:
        read_bag(str(folder), NAMES)
    assert storage.name in caught.value.message


def test_rosbag2_folder_whose_metadata_is_a_fifo_is_refused(tmp_path, fifo):
    """A rosbag2 folder whose metadata.yaml is a FIFO is refused as not a regular file."""
    folder = small_bag(tmp_path, "mcap")
    (folder / "metadata.yaml").unlink()
    fifo(folder / "metadata.yaml")
    with pytest.raises(InputError, match=r"metadata\.yaml: the bag metadata is not a regular"):
        read_bag(str(folder), NAMES)


def test_fifo_bag_on_the_command_line_is_one_error_line(tmp_path, fifo):
    """`inverse --trajectory pipe.bag` exits 3 with one line, without blocking."""
    path = fifo(tmp_path / "pipe.bag")
    assert "not a regular file" in one_error("inverse", "pendulum", "--trajectory", str(path))


def test_regular_bags_still_read(tmp_path):
    """The regular-file checks leave a real folder and a bare file readable."""
    for kind in ("mcap", "mcap-file"):
        (tmp_path / kind).mkdir()
        states = read_bag(str(small_bag(tmp_path / kind, kind)), NAMES)
        assert len(states.t) == 5



def mcap_records(raw: bytes) -> list[tuple[int, bytes]]:
    """The (opcode, body) records of an mcap file's bytes, between its magics."""
    import struct

    records, at = [], 8
    while at < len(raw) - 8:
        size = struct.unpack("<Q", raw[at + 1:at + 9])[0]
        records.append((raw[at], raw[at + 9:at + 9 + size]))
        at += 9 + size
    return records


@pytest.mark.parametrize("summary", [True, False])
def test_record_length_beyond_any_file_is_named(tmp_path, summary):
    """An mcap record declaring 2⁶² bytes is reported as such (it said '[Errno 22]
    Invalid argument' without a summary section, 'MemoryError' with one)."""
    import struct

    def record(opcode: int, body: bytes) -> bytes:
        return bytes([opcode]) + struct.pack("<Q", len(body)) + body

    raw = next(small_bag(tmp_path, "mcap").glob("*.mcap")).read_bytes()
    records = mcap_records(raw)
    lie = bytes([0x80]) + struct.pack("<Q", 2**62) + b"\0" * 16  # an unknown opcode
    out = bytearray(raw[:8]) + record(*records[0]) + lie  # after the Header record
    if summary:
        out += b"".join(record(*r) for r in records[1:]) + raw[-8:]
    else:  # the data section, an empty DataEnd and a Footer pointing at no summary
        out += b"".join(record(*r) for r in records[1:] if r[0] != 0x0F
                        and records.index(r) < [o for o, _ in records].index(0x0F))
        out += record(0x0F, struct.pack("<I", 0)) + record(0x02, struct.pack("<QQI", 0, 0, 0))
        out += raw[:8]
    forged = tmp_path / "forged.mcap"
    forged.write_bytes(bytes(out))
    with pytest.raises(InputError, match=r"a record declares (a length or offset beyond the "
                       r"largest file the system allows|more bytes than memory can hold)"):
        read_bag(str(forged), NAMES)
