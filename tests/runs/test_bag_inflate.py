"""Compression bombs in bags: a chunk, file or message that would inflate past robodyn's
bound is refused in one line, exit 3, before it is inflated."""

from __future__ import annotations

import re
import sqlite3
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli
from robodyn.runs.bag_inflate import MAX_MESSAGE_BYTES

from bag_support import Message, write_messages

HUGE = 900 * 1024**2  # [B] what the bombs inflate to
MAGIC = b"\x89MCAP0\r\n"


def _zstd_zeros(size: int) -> bytes:
    """A zstd frame of `size` zero bytes, built without holding them."""
    from backports import zstd

    compressor, block = zstd.ZstdCompressor(), bytes(1 << 20)
    return b"".join([compressor.compress(block) for _ in range(size >> 20)]
                    + [compressor.flush()])


def _record(op: int, body: bytes) -> bytes:
    return bytes([op]) + struct.pack("<Q", len(body)) + body


def _string(text: str) -> bytes:
    return struct.pack("<I", len(text)) + text.encode()


def _mcap(compressed: bytes, declared: int) -> bytes:
    """An unindexed MCAP of one zstd chunk declaring `declared` bytes uncompressed."""
    chunk = _record(0x06, struct.pack("<QQQI", 0, 1, declared, 0) + _string("zstd")
                    + struct.pack("<Q", len(compressed)) + compressed)
    return (MAGIC + _record(0x01, _string("ros2") + _string("hostile")) + chunk
            + _record(0x0F, struct.pack("<I", 0)) + _record(0x02, struct.pack("<QQI", 0, 0, 0))
            + MAGIC)


@pytest.fixture(scope="module")
def bomb() -> bytes:
    """900 MB of zeros as one zstd frame (about 28 KB)."""
    return _zstd_zeros(HUGE)


def _run(path: Path):  # type: ignore[no-untyped-def]
    result = CliRunner().invoke(cli, ["inverse", "pendulum", "--trajectory", str(path)])
    assert result.exit_code == 3, result.output
    errors = [line for line in result.stderr.splitlines() if line.startswith("Error:")]
    assert len(errors) == 1 and "Traceback" not in result.output
    return errors[0]


def _states(count: int = 50) -> list[Message]:
    t0 = 1_700_000_000_000_000_000
    return [Message(t0 + k * 2_000_000, t0 + k * 2_000_000, ["joint1"], [0.001 * k])
            for k in range(count)]


def test_an_mcap_chunk_declaring_900_mb_is_refused_before_inflating(tmp_path, bomb):
    """The field case: a 28 KB MCAP whose zstd chunk declares 900 MB: exit 3, the chunk
    and its declared size named."""
    path = tmp_path / "bomb.mcap"
    path.write_bytes(_mcap(bomb, HUGE))
    assert path.stat().st_size < 1024**2
    error = _run(path)
    assert error.startswith(f"Error: {path}: an MCAP chunk (zstd, {len(bomb)} bytes "
                            f"compressed) declares {HUGE} bytes uncompressed")


def test_a_chunk_lying_about_its_size_inflates_no_further(tmp_path, bomb):
    """A chunk declaring 1 MiB whose data inflate to 900 MB stops at the declared size."""
    path = tmp_path / "liar.mcap"
    path.write_bytes(_mcap(bomb, 1024**2))
    assert re.search(r"declaring 1048576 bytes, inflates to more than 1048576 bytes",
                     _run(path))


def test_bombs_stay_within_a_memory_limit(tmp_path, bomb):
    """Read under RLIMIT_AS 768 MiB, the 900 MB chunk is an input error, not MemoryError."""
    path = tmp_path / "bomb.mcap"
    path.write_bytes(_mcap(bomb, HUGE))
    code = ("import resource, sys; resource.setrlimit(resource.RLIMIT_AS, (768 << 20,) * 2)\n"
            "from robodyn.errors import InputError\nfrom robodyn.runs.bags import read_bag\n"
            f"try:\n    read_bag({str(path)!r}, ['joint1'])\n"
            "except InputError as exc:\n    print('refused', exc.message)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, env={"OPENBLAS_NUM_THREADS": "1", "PYTHONPATH":
                                            ":".join(p for p in sys.path if p)})
    assert done.stdout.startswith("refused") and f"declares {HUGE} bytes" in done.stdout, \
        done.stderr[-400:]


@pytest.mark.parametrize("compression", ["bz2", "lz4"])
def test_a_ros1_chunk_declaring_a_huge_size_is_refused(tmp_path, compression):
    """A real ROS 1 bag whose chunk header's `size` says 4 GB: refused at that chunk."""
    path = write_messages(tmp_path / "run.bag", "ros1", _states(), compression)
    data = bytearray(path.read_bytes())
    field = data.index(b"size=") + 5  # the first chunk's header (op=0x05 record)
    data[field:field + 4] = struct.pack("<I", 0xF000_0000)
    path.write_bytes(bytes(data))
    error = _run(path)
    assert re.search(rf"the ROS 1 chunk at byte \d+ \({compression}, \d+ bytes compressed\) "
                     rf"declares {0xF000_0000} bytes uncompressed", error), error


def test_a_compressed_rosbag2_message_bomb_is_refused(tmp_path, bomb):
    """A rosbag2 (sqlite3, zstd per message) message that inflates to 900 MB."""
    folder = write_messages(tmp_path / "bag", "sqlite3", _states(), "message")
    database = next(folder.glob("*.db3"))
    with sqlite3.connect(database) as connection:
        connection.execute("UPDATE messages SET data = ? WHERE id = "
                           "(SELECT min(id) FROM messages)", (bomb,))
    assert f"inflates to more than {MAX_MESSAGE_BYTES} bytes" in _run(folder)


def test_a_compressed_rosbag2_file_bomb_is_refused(tmp_path, bomb):
    """A rosbag2 bag with file compression whose storage file inflates to 900 MB."""
    folder = write_messages(tmp_path / "bag", "sqlite3", _states(), "file")
    storage = next(p for p in folder.iterdir() if p.suffix == ".zstd")
    storage.write_bytes(bomb)
    assert "the zstd-compressed file" in _run(folder)


@pytest.mark.parametrize("compression", ["storage", "file", "message"])
def test_compressed_bags_still_read(tmp_path, compression):
    """Benign compressed rosbag2 bags read as before, and rosbags is restored after."""
    import rosbags.rosbag2.reader as reader
    import rosbags.rosbag2.storage_mcap as mcap

    from robodyn.runs.bags import read_bag

    before = (dict(mcap.DECOMPRESSORS), reader.zstd)
    kind = "mcap" if compression == "storage" else "sqlite3"
    folder = write_messages(tmp_path / "bag", kind, _states(), compression)
    states = read_bag(str(folder), ["joint1"])
    np.testing.assert_array_equal(states.position[:, 0], 0.001 * np.arange(50))
    assert (dict(mcap.DECOMPRESSORS), reader.zstd) == before


def _list_storage_again(folder: Path, times: int) -> None:
    """Rewrite a rosbag2 folder's metadata.yaml to list its storage file `times` times."""
    import yaml

    meta = folder / "metadata.yaml"
    document = yaml.safe_load(meta.read_text())
    info = document["rosbag2_bagfile_information"]
    info["relative_file_paths"] = info["relative_file_paths"] * times
    meta.write_text(yaml.safe_dump(document))


@pytest.mark.parametrize("kind", ["sqlite3", "mcap"])
def test_a_storage_file_listed_twice_is_refused(tmp_path, kind):
    """metadata.yaml listing one storage file 1000 times is refused before any read."""
    folder = write_messages(tmp_path / "bag", kind, _states())
    _list_storage_again(folder, 1000)
    assert "relative_file_paths lists" in _run(folder)


def test_a_storage_file_under_a_folder_prefix_still_reads(tmp_path):
    """Foxy's entries carry the bag folder's name; rosbags reads them by name, so do we."""
    import yaml

    from robodyn.runs.bags import read_bag

    folder = write_messages(tmp_path / "bag", "sqlite3", _states())
    meta = folder / "metadata.yaml"
    document = yaml.safe_load(meta.read_text())
    info = document["rosbag2_bagfile_information"]
    info["relative_file_paths"] = [f"bag/{p}" for p in info["relative_file_paths"]]
    meta.write_text(yaml.safe_dump(document))
    assert len(read_bag(str(folder), ["joint1"]).t) == 50


def test_a_storage_file_resolving_outside_the_folder_is_refused(tmp_path):
    """A storage entry that is a symlink out of the bag folder is refused."""
    folder = write_messages(tmp_path / "bag", "sqlite3", _states())
    storage = next(p for p in folder.iterdir() if p.suffix == ".db3")
    outside = storage.rename(tmp_path / storage.name)
    storage.symlink_to(outside)
    assert "resolves outside the bag folder" in _run(folder)


def _repeat_chunk_indexes(path: Path, times: int) -> None:
    """Forge an MCAP's summary so that every chunk index record is listed `times` times
    (the footer's summary offset and CRC are zeroed, as a writer may leave them)."""
    data = bytearray(path.read_bytes())
    footer = len(data) - 8 - 29
    (start,) = struct.unpack_from("<Q", data, footer + 9)
    out, at = bytearray(data[:start]), start
    while data[at] not in (0x02, 0x0E):
        (size,) = struct.unpack_from("<Q", data, at + 1)
        record = bytes(data[at:at + 9 + size])
        out += record * (times if record[0] == 0x08 else 1)
        at += 9 + size
    tail = bytearray(data[footer:])
    tail[17:29] = bytes(12)
    path.write_bytes(bytes(out + tail))


def test_a_chunk_listed_many_times_is_refused(tmp_path):
    """An MCAP whose summary lists its chunk 1000 times is refused, naming the chunk."""
    folder = write_messages(tmp_path / "bag", "mcap", _states())
    _repeat_chunk_indexes(next(folder.glob("*.mcap")), 1000)
    assert re.search(r"lists the chunk at byte \d+ more than once", _run(folder))


def test_messages_read_are_bounded_by_the_bag_size(tmp_path, monkeypatch):
    """Without the listing checks, re-read messages still run out of the read budget:
    a storage file listed again (uncompressed sqlite3) and a chunk indexed again."""
    from robodyn.runs import bag_inflate, bags

    monkeypatch.setattr(bags, "_check_storage_files", lambda *_: None)
    monkeypatch.setattr(bags, "_check_chunk_indexes", lambda *_: None)
    monkeypatch.setattr(bag_inflate, "TOTAL_FLOOR", 0)
    listed = write_messages(tmp_path / "listed", "sqlite3", _states())
    _list_storage_again(listed, 1000)
    assert re.search(r"message \d+ takes the bytes read from this bag", _run(listed))
    indexed = write_messages(tmp_path / "indexed", "mcap", _states())
    _repeat_chunk_indexes(next(indexed.glob("*.mcap")), 1000)
    assert "uncompressed MCAP chunk" in _run(indexed)
