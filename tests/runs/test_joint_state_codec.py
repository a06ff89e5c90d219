"""The JointState decoder on messages serialized by rosbags (the independent reference):
its numpy path against rosbags' own deserializer, for ROS 2 CDR and ROS 1, layouts that
vary, unwanted joints, and messages it must refuse."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.errors import InputError
from robodyn.runs import joint_state_codec as C


def _serializer(ros1: bool):  # type: ignore[no-untyped-def]
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    types = store.types
    state, header = types[C.JOINT_STATE], types["std_msgs/msg/Header"]
    stamp = types["builtin_interfaces/msg/Time"]

    def serialize(sec: int, nsec: int, names, position, velocity=(), effort=(),  # type: ignore[no-untyped-def]
                  frame: str = "base") -> bytes:
        time = stamp(sec=sec, nanosec=nsec)
        head = (header(seq=7, stamp=time, frame_id=frame) if ros1
                else header(stamp=time, frame_id=frame))
        msg = state(header=head, name=list(names),
                    position=np.asarray(position, dtype=np.float64),
                    velocity=np.asarray(velocity, dtype=np.float64),
                    effort=np.asarray(effort, dtype=np.float64))
        data = (store.serialize_ros1 if ros1 else store.serialize_cdr)(msg, C.JOINT_STATE)
        return bytes(data)

    return serialize


def _run(ros1: bool, rng: np.random.Generator, count: int = 20):  # type: ignore[no-untyped-def]
    """`count` messages of joints a, b, c (c unwanted) with velocity, no effort, then
    two with another layout (b only, with effort, a longer frame id)."""
    serialize = _serializer(ros1)
    q, qd = rng.normal(size=(count, 3)), rng.normal(size=(count, 3))
    raws = [serialize(100 + k, 1000 * k, ["a", "b", "c"], q[k], qd[k]) for k in range(count)]
    raws += [serialize(200, 5, ["b"], [0.25], (), [1.5], frame="base_link_2"),
             serialize(201, 6, ["b"], [0.5], (), [2.5], frame="base_link_2")]
    receive = [10**9 * k for k in range(len(raws))]
    return raws, receive, q, qd


def _by_names(groups):  # type: ignore[no-untyped-def]
    return {g.names: g for g in groups}


@pytest.mark.parametrize("ros1", [False, True])
def test_decoded_values_are_the_messages(rng, ros1):
    """Positions and velocities of the wanted joints in message order, the stamp in
    ns, effort None where the messages have none; the unwanted joint is only `seen`."""
    raws, receive, q, qd = _run(ros1, rng)
    decoder = C.Decoder(ros1, ["b", "a"])
    groups = _by_names(decoder.decode(raws, 0, receive))
    assert set(groups) == {("a", "b"), ("b",)}
    main = groups["a", "b"]
    np.testing.assert_array_equal(main.index, np.arange(20))
    np.testing.assert_array_equal(main.stamp, (100 + np.arange(20)) * 10**9 + 1000 *
                                  np.arange(20))
    np.testing.assert_array_equal(main.position, q[:, :2])
    np.testing.assert_array_equal(main.velocity, qd[:, :2])
    assert main.effort is None
    other = groups["b",]
    np.testing.assert_array_equal(other.index, [20, 21])
    np.testing.assert_array_equal(other.effort, [[1.5], [2.5]])
    assert other.velocity is None and decoder.seen == {"a", "b", "c"}


@pytest.mark.parametrize("ros1", [False, True])
def test_numpy_path_equals_rosbags_deserializer(rng, ros1):
    """The same messages decoded with numpy (fast) and by rosbags, message by message
    (slow, or past MAX_LAYOUTS), give identical groups."""
    raws, receive, _, _ = _run(ros1, rng)

    def groups(decoder: C.Decoder):  # type: ignore[no-untyped-def]
        return {names: (g.index.tolist(), g.stamp.tolist(), g.position.tolist(),
                        None if g.velocity is None else g.velocity.tolist(),
                        None if g.effort is None else g.effort.tolist())
                for names, g in _by_names(decoder.decode(raws, 3, [0] * 3 + receive)).items()}

    fast = C.Decoder(ros1, ["a", "b"])
    reference = groups(C.Decoder(ros1, ["a", "b"], fast=False))
    assert groups(fast) == reference and fast.layouts == 2
    past = C.Decoder(ros1, ["a", "b"])
    past.layouts = C.MAX_LAYOUTS
    assert groups(past) == reference
    assert reference[("a", "b")][0] == list(range(3, 23))  # numbered from `first`


def test_walk_reads_the_layout_or_gives_up(rng):
    """A CDR message's layout: names, the stamp at byte 4, the arrays where its bytes
    are; big-endian CDR and truncated bytes are left to rosbags (None)."""
    raw = _serializer(False)(1, 2, ["j1", "j22"], [0.5, 1.5], [], [3.0, 4.0])
    layout = C._walk(raw, False)
    assert layout is not None and layout.names == ("j1", "j22") and layout.sec == 4
    (po, pn), (_, vn), (eo, en) = layout.arrays
    assert (pn, vn, en) == (2, 0, 2)
    assert np.frombuffer(raw[po:po + 16], "<f8").tolist() == [0.5, 1.5]
    assert np.frombuffer(raw[eo:eo + 16], "<f8").tolist() == [3.0, 4.0]
    assert not layout.mask[4:12].any() and not layout.mask[po:po + 16].any()
    assert C._walk(b"\x01\x00" + raw[2:], False) is None
    assert C._walk(raw[:30], False) is None


@pytest.mark.parametrize(("names", "sizes", "message"), [
    (("a", "b", "a"), (3, 0, 0), "joint 'a' appears twice"),
    (("a", "b"), (1, 0, 0), "2 joint names but 1 positions"),
    (("a", "b"), (2, 1, 0), "2 joint names but 1 velocities"),
    (("a", "b"), (2, 2, 3), "2 joint names but 3 efforts"),
])
def test_array_sizes_must_fit_the_names(names, sizes, message):
    """One position per name, velocity and effort empty or full, no name twice: else
    an error naming the message (1-based) and its receive time."""
    with pytest.raises(InputError) as caught:
        C._check_sizes(names, *sizes, 1, [0, 2_500_000_000])
    assert caught.value.message == f"message 2 (received 2.500000000 s): {message}"


@pytest.mark.parametrize("fast", [True, False])
def test_bad_messages_are_refused(fast):
    """Bytes rosbags cannot decode, and a stamp's nanoseconds beyond a second, are
    errors naming the message."""
    serialize = _serializer(False)
    good = serialize(1, 0, ["a"], [0.0])
    with pytest.raises(InputError, match=r"message 2 \(received 1\.000000000 s\): not a "
                                         "decodable JointState"):
        C.Decoder(False, ["a"], fast=fast).decode([good, b"\x00\x01\x00\x00\xff"], 0,
                                                  [0, 10**9])
    with pytest.raises(InputError, match="header stamp nanosec = 1000000000 is outside"):
        C.Decoder(False, ["a"], fast=fast).decode([serialize(1, 10**9, ["a"], [0.0])], 0, [0])


def test_messages_without_wanted_joints_give_no_group(rng):
    """Messages carrying only joints the robot lacks decode to no group, but are seen."""
    decoder = C.Decoder(False, ["x"])
    assert decoder.decode(_run(False, rng)[0], 0, list(range(22))) == []
    assert decoder.seen == {"a", "b", "c"}
