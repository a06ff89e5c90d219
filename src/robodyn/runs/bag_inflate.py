"""Bounded decompression of bags: nothing is inflated past a bound set by the bag's size.

rosbags inflates a compressed chunk (MCAP zstd/lz4 chunks, ROS 1 bz2/lz4 chunks) or a
compressed rosbag2 file or message whole, before robodyn's message limits can act: a
28 KB MCAP whose one zstd chunk declares 900 MB took 1.9 GB and a minute. While a bag is
read, `bounded` replaces rosbags' decompressors with ones that

- refuse, before inflating, a chunk whose declared uncompressed size (MCAP
  `uncompressed_size`, ROS 1 chunk header `size`) exceeds `chunk_limit`: at most
  `MAX_CHUNK_BYTES`, and for a small bag max(`CHUNK_FLOOR`, `CHUNK_RATIO` × its size);
- never produce more than the declared size (a chunk lying about it is refused), a
  compressed rosbag2 message more than `MAX_MESSAGE_BYTES`, a compressed rosbag2 file
  more than what is left of the budget;
- count everything inflated against one budget per read: max(`TOTAL_FLOOR`,
  `TOTAL_RATIO` × the bag's size), which bounds the time too (a chunk that rosbags
  inflates again, per pass or per topic switch, counts again; so does an uncompressed
  MCAP chunk, which a summary may list many times);
- count every message read (its bytes and `MESSAGE_OVERHEAD`) against a second budget
  of the same size, which bounds uncompressed storage too: a message is read once per
  entry of a storage file, chunk or index that lists it, so a forged `metadata.yaml` or
  chunk index listing one file or chunk a thousand times runs out of it.

A real JointState bag inflates 7- to 12-fold in all (zstd MCAP, bz2 and lz4 ROS 1, a
robot at rest; one zstd chunk of 1 MiB 21-fold), so the ratios leave room; a run file
under 1 MB inflates at most 32 MiB per chunk and 24 MB in all (measured at worst, 24 MB
of the smallest MCAP records, which rosbags walks one by one: 8.6 s, 143 MB).
"""

from __future__ import annotations

import bz2
import contextlib
import functools
from collections.abc import Callable, Iterator
from pathlib import Path
from types import ModuleType
from typing import IO, TYPE_CHECKING, BinaryIO, Protocol, cast

from lz4.frame import LZ4FrameDecompressor

if TYPE_CHECKING:
    from rosbags.rosbag1.reader import Chunk, Reader

MAX_CHUNK_BYTES = 256 * 1024**2  # [B] declared uncompressed size of one chunk, any bag
CHUNK_FLOOR = 8 * 1024**2  # [B] a chunk of a small bag may always declare this much
CHUNK_RATIO = 32  # a chunk may declare up to this many times the bag's size
TOTAL_FLOOR = 24 * 1024**2  # [B] inflated in all, for a small bag
TOTAL_RATIO = 24  # inflated in all, per byte of the bag
MAX_MESSAGE_BYTES = 1024**2  # a compressed rosbag2 message inflates to at most this
MESSAGE_OVERHEAD = 32  # [B] counted per message read, besides its bytes (an empty one too)


class Decompressor(Protocol):
    """What bz2, lz4.frame and zstd decompressors share: bounded output, the end of a
    frame, the bytes after it."""

    eof: bool
    unused_data: bytes

    def decompress(self, data: bytes, max_length: int = -1) -> bytes: ...


NewDecompressor = Callable[[], Decompressor]


class InflateRefused(Exception):
    """A chunk, file or message that would inflate past the bound (one-line message)."""


class Budget:
    """What one read of a bag may inflate.

    Args:
        size: the bag's files' total size [B].
    """

    def __init__(self, size: int) -> None:
        self.chunk_limit = min(MAX_CHUNK_BYTES, max(CHUNK_FLOOR, CHUNK_RATIO * size))
        self.total = max(TOTAL_FLOOR, TOTAL_RATIO * size)
        self.left = self.total
        self.messages_left = self.total

    def declare(self, what: str, declared: int) -> None:
        """Refuse a chunk whose declared size is over the chunk limit."""
        if declared > self.chunk_limit:
            raise InflateRefused(f"{what} declares {declared} bytes uncompressed, more than "
                                 f"the {self.chunk_limit} robodyn inflates from one chunk "
                                 "of a bag this size")

    def take(self, what: str, size: int) -> None:
        """Count `size` inflated bytes; refuse when the budget is spent."""
        if size > self.left:
            raise InflateRefused(f"{what} would take the bytes inflated from this bag past "
                                 f"{self.total} (robodyn's bound for a bag this size)")
        self.left -= size

    def read(self, count: int, size: int) -> None:
        """Count the `count`-th message read, of `size` bytes; refuse when the message
        budget is spent (a bag whose files or chunks are listed again and again)."""
        self.messages_left -= size + MESSAGE_OVERHEAD
        if self.messages_left < 0:
            raise InflateRefused(f"message {count} takes the bytes read from this bag past "
                                 f"{self.total} (robodyn's bound for a bag this size; are its "
                                 "files or chunks listed more than once?)")


def bag_size(path: Path) -> int:
    """The bytes of a bag: a file's size, or the files directly in a rosbag2 folder."""
    if path.is_dir():
        return sum(p.stat().st_size for p in path.iterdir() if p.is_file())
    return path.stat().st_size


def inflate(new: NewDecompressor, data: bytes, limit: int, what: str) -> bytes:
    """Every frame of `data` decompressed by decompressors from `new`, at most `limit`
    bytes (bz2, lz4.frame and zstd decompressors share this interface).

    Raises:
        InflateRefused: more than `limit` bytes would come out.
    """
    pieces, size = [], 0
    while True:
        decompressor = new()
        piece = decompressor.decompress(data, max_length=limit - size + 1)
        size += len(piece)
        if size > limit:
            raise InflateRefused(f"{what} inflates to more than {limit} bytes")
        pieces.append(piece)
        data = decompressor.unused_data if decompressor.eof else b""
        if not data:
            return b"".join(pieces)


def _decompressors(zstd: ModuleType) -> dict[str, NewDecompressor]:
    """New bounded-output decompressors by compression name (zstd: rosbags' module)."""
    return {"bz2": bz2.BZ2Decompressor, "lz4": LZ4FrameDecompressor,
            "zstd": zstd.ZstdDecompressor}


def _chunk(budget: Budget, kind: str, new: NewDecompressor, what: str, data: bytes,
           declared: int) -> bytes:
    """A chunk that declares its uncompressed size: checked, then inflated to it."""
    what = f"{what} ({kind}, {len(data)} bytes compressed)"
    budget.declare(what, declared)
    budget.take(what, declared)
    return inflate(new, data, declared, f"{what}, declaring {declared} bytes,")


def _plain_chunk(budget: Budget, data: bytes, declared: int) -> bytes:
    """An uncompressed MCAP chunk, counted as inflated (a summary may list it often)."""
    budget.take(f"an uncompressed MCAP chunk ({len(data)} bytes)", len(data))
    return data


@contextlib.contextmanager
def bounded(size: int) -> Iterator[Budget]:
    """rosbags' decompressors replaced by bounded ones for one read of a bag of `size`
    bytes; restored afterwards."""
    import rosbags.rosbag1.reader as ros1
    import rosbags.rosbag2.reader as ros2
    import rosbags.rosbag2.storage_mcap as mcap

    budget = Budget(size)
    new = _decompressors(mcap.zstd)
    saved_mcap = dict(mcap.DECOMPRESSORS)
    saved_read_chunk, saved_zstd = ros1.Reader.read_chunk, ros2.zstd
    for kind in ("zstd", "lz4"):
        mcap.DECOMPRESSORS[kind] = functools.partial(_chunk, budget, kind, new[kind],
                                                     "an MCAP chunk")
    mcap.DECOMPRESSORS[""] = functools.partial(_plain_chunk, budget)
    bounded_read = _ros1_read_chunk(budget, new, saved_read_chunk)
    ros1.Reader.read_chunk = bounded_read  # type: ignore[method-assign, assignment]
    ros2.zstd = _Rosbag2Zstd(budget, saved_zstd)  # type: ignore[assignment]
    try:
        yield budget
    finally:
        mcap.DECOMPRESSORS.clear()
        mcap.DECOMPRESSORS.update(saved_mcap)
        ros1.Reader.read_chunk = saved_read_chunk  # type: ignore[method-assign]
        ros2.zstd = saved_zstd


def _ros1_read_chunk(budget: Budget, new: dict[str, NewDecompressor],
                     read_chunk: Callable[[Reader], Chunk]) -> Callable[[Reader], Chunk]:
    """rosbags' ROS 1 `Reader.read_chunk`, its decompressor bounded by the chunk
    header's `size` (rosbags does not read it)."""
    from rosbags.rosbag1.reader import Header, RecordType

    def bounded_read_chunk(reader: Reader) -> Chunk:
        bio = cast("BinaryIO", reader.bio)  # open: rosbags reads chunks of an open bag
        start = bio.tell()
        header = Header.read(bio, RecordType.CHUNK)
        kind, declared = header.get_string("compression"), header.get_uint32("size")
        bio.seek(start)
        chunk = read_chunk(reader)
        if kind == "none":
            return chunk
        what = f"the ROS 1 chunk at byte {start}"
        budget.declare(f"{what} ({kind}, {chunk.datasize} bytes compressed)", declared)
        if kind not in new:
            return chunk  # rosbags has refused it already
        return chunk._replace(decompressor=functools.partial(
            _chunk, budget, kind, new[kind], what, declared=declared))

    return bounded_read_chunk


class _Rosbag2Zstd:
    """The `zstd` module as rosbags' rosbag2 reader sees it: a compressed message inflates
    to at most MAX_MESSAGE_BYTES, a compressed file to what is left of the budget."""

    def __init__(self, budget: Budget, zstd: ModuleType) -> None:
        self._budget, self._zstd = budget, zstd

    def __getattr__(self, name: str) -> object:
        return getattr(self._zstd, name)

    def decompress(self, data: bytes) -> bytes:
        what = f"a zstd-compressed message ({len(data)} bytes)"
        raw = inflate(self._zstd.ZstdDecompressor, data, MAX_MESSAGE_BYTES, what)
        self._budget.take(what, len(raw))
        return raw

    def open(self, file: str | Path | IO[bytes], mode: str = "rb",
             **kwargs: object) -> _CountedReader:
        return _CountedReader(self._zstd.open(file, mode, **kwargs), self._budget,
                              getattr(file, "name", "the storage file"))


class _CountedReader:
    """A decompressing file whose every byte read counts against the budget."""

    def __init__(self, stream: IO[bytes], budget: Budget, name: object) -> None:
        self._stream, self._budget = stream, budget
        self._what = f"the zstd-compressed file {Path(str(name)).name}"

    def read(self, size: int = -1) -> bytes:
        step = self._budget.left + 1 if size is None or size < 0 else size
        data = self._stream.read(min(step, self._budget.left + 1))
        self._budget.take(self._what, len(data))
        return data

    def __enter__(self) -> _CountedReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self._stream.close()
