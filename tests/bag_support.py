"""Test bags written with rosbags' own writers (the independent reference for reading).

Kinds: "sqlite3" (a rosbag2 folder, .db3), "mcap" (a rosbag2 folder, .mcap),
"mcap-file" (a bare .mcap, no metadata.yaml), "db3-file" (a bare .db3), "ros1" (.bag).
"""

from __future__ import annotations

import shutil
import struct
import tempfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

KINDS = ("sqlite3", "mcap", "mcap-file", "db3-file", "ros1")
SUFFIX = {"mcap-file": "run.mcap", "db3-file": "run.db3", "ros1": "run.bag"}
JOINT_STATE = "sensor_msgs/msg/JointState"
T0 = 1_700_000_000_000_000_000  # [ns]


def bag_path(folder: Path, kind: str) -> Path:
    """Where a bag of `kind` goes in `folder` (a folder for rosbag2, else a file)."""
    return folder / SUFFIX.get(kind, kind)


@dataclass
class Message:
    """One JointState to write: receive time and header stamp [ns], names and arrays."""

    receive_ns: int
    stamp_ns: int
    names: Sequence[str]
    position: Sequence[float]
    velocity: Sequence[float] = ()
    effort: Sequence[float] = ()
    topic: str = "/joint_states"
    frame_id: str = ""
    nanosec: int | None = None  # written as the stamp's nanosec instead (a broken recorder)


@dataclass
class Other:
    """A std_msgs/msg/String message on another topic."""

    receive_ns: int
    topic: str = "/chatter"
    text: str = "hello"


def write_messages(path: Path, kind: str, messages: Iterable[Message | Other],
                   compression: str | None = None) -> Path:
    """Write messages, in the order given (as a recorder would), to a new bag at `path`.

    compression: ROS 1 "bz2" or "lz4" (chunks); rosbag2 "message" or "file" (zstd), or
    "storage" (zstd mcap chunks; mcap kinds only).
    """
    from rosbags.typesys import Stores, get_typestore

    ros1 = kind == "ros1"
    store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    types = store.types
    joint_state, header = types[JOINT_STATE], types["std_msgs/msg/Header"]
    stamp_type, string = types["builtin_interfaces/msg/Time"], types["std_msgs/msg/String"]
    serialize = store.serialize_ros1 if ros1 else store.serialize_cdr
    if ros1:
        from rosbags.rosbag1 import Writer as Ros1Writer

        writer, target = Ros1Writer(path), path
        if compression:
            writer.set_compression(Ros1Writer.CompressionFormat[compression.upper()])
    else:
        from rosbags.rosbag2 import StoragePlugin, Writer

        plugin = StoragePlugin.MCAP if kind.startswith("mcap") else StoragePlugin.SQLITE3
        target = path if kind in ("sqlite3", "mcap") else Path(tempfile.mkdtemp()) / path.stem
        writer = Writer(target, version=9, storage_plugin=plugin)
        if compression:
            from rosbags.rosbag2 import CompressionFormat, CompressionMode

            writer.set_compression(CompressionMode[compression.upper()], CompressionFormat.ZSTD)
    with writer:
        connections: dict[str, object] = {}

        def connection(topic: str, msgtype: str) -> object:
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, typestore=store)
            return connections[topic]

        for seq, m in enumerate(messages):
            if isinstance(m, Other):
                raw = serialize(string(data=m.text), string.__msgtype__)
                writer.write(connection(m.topic, string.__msgtype__), m.receive_ns, raw)
                continue
            stamp = stamp_type(sec=m.stamp_ns // 1_000_000_000,
                               nanosec=m.stamp_ns % 1_000_000_000 if m.nanosec is None
                               else m.nanosec)
            head = (header(seq=seq, stamp=stamp, frame_id=m.frame_id) if ros1
                    else header(stamp=stamp, frame_id=m.frame_id))
            msg = joint_state(header=head, name=list(m.names),
                              position=np.asarray(m.position, dtype=np.float64),
                              velocity=np.asarray(m.velocity, dtype=np.float64),
                              effort=np.asarray(m.effort, dtype=np.float64))
            writer.write(connection(m.topic, JOINT_STATE), m.receive_ns,
                         serialize(msg, JOINT_STATE))
    if kind in ("mcap-file", "db3-file"):
        storage = next(target.glob("*.mcap" if kind == "mcap-file" else "*.db3"))
        shutil.move(storage, path)
        shutil.rmtree(target.parent)
    return path


def write_joint_state_bag(path: Path, kind: str, t: np.ndarray, names: Sequence[str],
                          position: np.ndarray, velocity: np.ndarray | None = None,
                          effort: np.ndarray | None = None, *, topic: str = "/joint_states",
                          stamps: bool = True, latency_ns: int = 250_000) -> Path:
    """A bag with one JointState per row of `position` (N, n), stamped T0 + t [s].

    stamps=False writes header stamps of 0 (a driver that does not stamp); the receive
    time is the stamp plus `latency_ns`.
    """
    stamp = T0 + np.round(np.asarray(t) * 1e9).astype(np.int64)
    return write_messages(path, kind, (
        Message(int(stamp[k]) + latency_ns, int(stamp[k]) if stamps else 0, names,
                position[k], () if velocity is None else velocity[k],
                () if effort is None else effort[k], topic) for k in range(len(stamp))))


def _mcap_summary(data: bytes) -> tuple[int, int, list[bytes]]:
    """An MCAP's footer position, summary start and summary records (up to the summary
    offsets or the footer)."""
    footer = len(data) - 8 - 29
    (start,) = struct.unpack_from("<Q", data, footer + 9)
    records, at = [], start
    while start and data[at] not in (0x02, 0x0E):
        (size,) = struct.unpack_from("<Q", data, at + 1)
        records.append(bytes(data[at:at + 9 + size]))
        at += 9 + size
    return footer, start, records


def _without_message_indexes(record: bytes) -> bytes:
    """A chunk index record whose message index offsets are empty (a writer asked for
    chunk indexes only: mcap's `index_types=IndexType.CHUNK`)."""
    body = record[9:]
    (size,) = struct.unpack_from("<I", body, 32)
    rest = body[36 + size:]
    new = body[:32] + struct.pack("<I", 0) + struct.pack("<Q", 0) + rest[8:]
    return bytes([record[0]]) + struct.pack("<Q", len(new)) + new


def reindex_mcap(path: Path, mode: str) -> Path:
    """Rewrite an MCAP's summary as other writers leave it: "no-summary" (the footer's
    summary start 0, as a writer asked for no index, or a recorder killed before it
    closed the file and recovered without one), "chunk-indexes-only" (chunk indexes
    without message index offsets). The footer's summary offset and CRC are zeroed."""
    data = path.read_bytes()
    footer, start, records = _mcap_summary(data)
    tail = bytearray(data[footer:])
    tail[9:29] = bytes(20)
    if mode == "no-summary":
        path.write_bytes(data[:start] + bytes(tail))
        return path
    assert mode == "chunk-indexes-only", mode
    kept = [_without_message_indexes(r) if r[0] == 0x08 else r for r in records]
    struct.pack_into("<Q", tail, 9, start)
    path.write_bytes(data[:start] + b"".join(kept) + bytes(tail))
    return path
