"""Serialized sensor_msgs/JointState messages decoded into arrays, many at a time.

Messages of one topic nearly always share one byte layout (the same names, frame_id and
array sizes; only the stamp and the numbers change). Those are decoded together with
numpy from one buffer, 3–4× faster than rosbags' per-message deserializer; any message
that does not fit a repeated layout (and big-endian CDR) goes through rosbags' own
deserializer, so results are exact either way (the tests compare both paths:
tests/runs/test_bags.py). Kept for its measured gain: benchmarks/bag.py (a 100,000-message
bag against a rosbags script deserializing each message).

Layouts: ROS 2 CDR (4-byte encapsulation header, alignment counted from byte 4, an empty
float64 sequence has no padding) and ROS 1 (little endian, no alignment, `uint32 seq`
first, strings without NUL).
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from robodyn.errors import InputError, one_line
from robodyn.runs.joint_states import Group, check_stamps, seconds

JOINT_STATE = "sensor_msgs/msg/JointState"
MAX_LAYOUTS = 64  # distinct layouts decoded with numpy before rosbags takes the rest


@dataclass(frozen=True)
class _Layout:
    names: tuple[str, ...]
    sec: int  # byte offset of the stamp's seconds (nanoseconds follow)
    arrays: tuple[tuple[int, int], ...]  # (offset, count) of position, velocity, effort
    mask: np.ndarray  # bytes that must equal the first message's (all but stamp, seq, data)


class Decoder:
    """Decodes batches of raw JointState messages into `Group`s of the wanted joints.

    Args:
        ros1: ROS 1 serialization (else CDR).
        joints: the robot's joint names (others are dropped, but remembered in `seen`).
        fast: decode repeated layouts with numpy (False: rosbags for every message).
    """

    def __init__(self, ros1: bool, joints: list[str], fast: bool = True) -> None:
        self.ros1 = ros1
        self.wanted = set(joints)
        self.fast = fast
        self.seen: set[str] = set()
        self.layouts = 0
        self._store: object | None = None

    def decode(self, raws: list[bytes], first: int, receive: Sequence[int]) -> list[Group]:
        """Groups of the messages `raws`, numbered from `first`; receive times [ns] of
        every message so far (for messages naming a message)."""
        groups: list[Group] = []
        slow: list[int] = [] if self.fast else list(range(len(raws)))
        lengths = np.fromiter(map(len, raws), dtype=np.int64, count=len(raws))
        for length in np.unique(lengths) if self.fast else ():
            index = np.flatnonzero(lengths == length)
            block = np.frombuffer(b"".join([raws[i] for i in index]), dtype=np.uint8)
            block = block.reshape(len(index), int(length))
            remaining = np.arange(len(index))
            while remaining.size:
                self.layouts += 1
                layout = (_walk(bytes(block[remaining[0]]), self.ros1)
                          if self.layouts <= MAX_LAYOUTS else None)
                if layout is None:
                    slow.extend(index[remaining].tolist())
                    break
                same = (block[remaining][:, layout.mask]
                        == block[remaining[0], layout.mask]).all(axis=1)
                rows = remaining[same]
                remaining = remaining[~same]
                groups.append(self._from_block(block[rows], index[rows] + first, layout,
                                               receive))
        if slow:
            groups.extend(self._decode_slow(raws, sorted(slow), first, receive))
        return [g for g in groups if g.names]

    def _from_block(self, block: np.ndarray, index: np.ndarray, layout: _Layout,
                    receive: Sequence[int]) -> Group:
        sec = _view(block, layout.sec, 1, "<u4" if self.ros1 else "<i4")[:, 0]
        nsec = _view(block, layout.sec + 4, 1, "<u4")[:, 0]
        check_stamps(sec, nsec, index, receive)
        (po, pn), (vo, vn), (eo, en) = layout.arrays
        _check_sizes(layout.names, pn, vn, en, int(index[0]), receive)
        k = len(layout.names)
        return self._group(index, sec.astype(np.int64) * 1_000_000_000 + nsec, layout.names,
                           _view(block, po, k, "<f8"),
                           _view(block, vo, k, "<f8") if vn else None,
                           _view(block, eo, k, "<f8") if en else None)

    def _group(self, index: np.ndarray, stamp: np.ndarray, names: tuple[str, ...],
               position: np.ndarray, velocity: np.ndarray | None,
               effort: np.ndarray | None) -> Group:
        """A group of the wanted joints only."""
        self.seen.update(names)
        keep = [i for i, name in enumerate(names) if name in self.wanted]

        def pick(values: np.ndarray | None) -> np.ndarray | None:
            return None if values is None else np.ascontiguousarray(values[:, keep])

        return Group(index, stamp, tuple(names[i] for i in keep), pick(position),  # type: ignore[arg-type]
                     pick(velocity), pick(effort))

    def _decode_slow(self, raws: list[bytes], index: list[int], first: int,
                     receive: Sequence[int]) -> list[Group]:
        """rosbags' deserializer, message by message; grouped by names."""
        decode = self._deserializer()
        buckets: dict[tuple, list] = {}
        for i in index:
            try:
                msg = decode(raws[i], JOINT_STATE)
            except Exception as exc:  # rosbags raises assorted errors on bad bytes
                raise InputError(f"message {first + i + 1} (received "
                                 f"{seconds(receive[first + i])} s): not a decodable "
                                 f"JointState: {one_line(str(exc))}") from exc
            names = tuple(msg.name)
            _check_sizes(names, len(msg.position), len(msg.velocity), len(msg.effort),
                         first + i, receive)
            key = (names, len(msg.velocity) > 0, len(msg.effort) > 0)
            sec, nsec = int(msg.header.stamp.sec), int(msg.header.stamp.nanosec)
            check_stamps(np.array([sec]), np.array([nsec]), np.array([first + i]), receive)
            stamp = sec * 1_000_000_000 + nsec
            buckets.setdefault(key, []).append((first + i, stamp, msg))
        groups = []
        for (names, has_v, has_e), items in buckets.items():
            k = len(names)

            def rows(field: str, items: list = items, k: int = k) -> np.ndarray:
                return np.array([getattr(m, field) for *_, m in items],
                                dtype=float).reshape(-1, k)

            groups.append(self._group(
                np.array([i for i, _, _ in items]),
                np.array([s for _, s, _ in items], dtype=np.int64), names, rows("position"),
                rows("velocity") if has_v else None, rows("effort") if has_e else None))
        return groups

    def _deserializer(self) -> Callable:
        from rosbags.typesys import Stores, get_typestore

        if self._store is None:
            self._store = get_typestore(Stores.ROS1_NOETIC if self.ros1 else
                                        Stores.ROS2_HUMBLE)
        store = self._store
        return store.deserialize_ros1 if self.ros1 else store.deserialize_cdr  # type: ignore[attr-defined]


def _view(block: np.ndarray, offset: int, count: int, dtype: str) -> np.ndarray:
    size = np.dtype(dtype).itemsize
    return np.ascontiguousarray(block[:, offset:offset + count * size]).view(dtype).reshape(
        len(block), count)


def _walk(raw: bytes, ros1: bool) -> _Layout | None:
    """The byte layout of one serialized JointState; None if this decoder cannot tell."""
    try:
        u32 = struct.Struct("<I").unpack_from
        if not ros1 and raw[:2] != b"\x00\x01":  # only little-endian plain CDR here
            return None
        sec, p = 4, 12

        def align(q: int, a: int) -> int:
            return q if ros1 else 4 + ((q - 4 + a - 1) & -a)

        nul = 0 if ros1 else 1
        p += 4 + u32(raw, p)[0]  # frame_id
        p = align(p, 4)
        count = u32(raw, p)[0]
        p += 4
        names = []
        for _ in range(count):
            p = align(p, 4)
            size = u32(raw, p)[0]
            names.append(bytes(raw[p + 4:p + 4 + size - nul]).decode())
            p += 4 + size
        arrays = []
        for _ in range(3):
            p = align(p, 4)
            count = u32(raw, p)[0]
            p += 4
            if count:
                p = align(p, 8)
            arrays.append((p, count))
            p += 8 * count
        if p > len(raw) or len(raw) - p >= 8:  # only CDR's end padding may follow
            return None
    except (struct.error, UnicodeDecodeError, IndexError):
        return None
    mask = np.ones(len(raw), dtype=bool)
    mask[sec:sec + 8] = False
    if ros1:
        mask[0:4] = False  # seq
    for offset, count in arrays:
        mask[offset:offset + 8 * count] = False
    return _Layout(tuple(names), sec, tuple(arrays), mask)


def _check_sizes(names: tuple, positions: int, velocities: int, efforts: int, message: int,
                 receive: Sequence[int]) -> None:
    """A JointState's arrays: one position per name; velocity and effort empty or full."""
    where = f"message {message + 1} (received {seconds(receive[message])} s)"
    if len(set(names)) != len(names):
        twice = next(x for x in names if names.count(x) > 1)
        raise InputError(f"{where}: joint '{one_line(twice)}' appears twice")
    if positions != len(names):
        raise InputError(f"{where}: {len(names)} joint names but {positions} positions")
    for label, count in (("velocities", velocities), ("efforts", efforts)):
        if count not in (0, len(names)):
            raise InputError(f"{where}: {len(names)} joint names but {count} {label}",
                             "JointState arrays are empty or have one value per name")
