"""Bags written by rosbags' own writers read back exactly: every kind, merging, errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robodyn.errors import InputError
from robodyn.runs import bags
from robodyn.runs.bags import read_bag

from bag_support import (
    KINDS,
    SUFFIX,
    T0,
    Message,
    Other,
    bag_path,
    reindex_mcap,
    write_joint_state_bag,
    write_messages,
)

NAMES = [f"joint{i}" for i in range(1, 8)]


def motion(t: np.ndarray, n: int = 7) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q̇, q̈ of q_j = a_j sin(2π f_j t + φ_j)."""
    j = np.arange(n)
    a, f, phi = 0.3 + 0.1 * j, 0.5 + 0.25 * j, 0.2 * j
    w = 2 * np.pi * f
    arg = w * t[:, None] + phi
    return a * np.sin(arg), a * w * np.cos(arg), -a * w**2 * np.sin(arg)


@pytest.fixture(params=KINDS)
def kind(request: pytest.FixtureRequest) -> str:
    return request.param


@pytest.mark.parametrize("fast", [True, False])
def test_round_trip_every_kind(tmp_path: Path, kind: str, fast: bool) -> None:
    """Positions, velocities, efforts and stamps read back bit for bit, both decoders."""
    t = np.arange(500) * 1e-3
    q, qd, _ = motion(t)
    tau = 2.0 * qd
    path = write_joint_state_bag(bag_path(tmp_path, kind), kind, t, NAMES, q, qd, tau)
    got = read_bag(str(path), NAMES, fast=fast)
    np.testing.assert_allclose(got.t, t, rtol=0, atol=1e-12)
    assert got.origin_ns == T0
    np.testing.assert_array_equal(got.position, q)
    np.testing.assert_array_equal(got.velocity, qd)
    np.testing.assert_array_equal(got.effort, tau)


@pytest.mark.parametrize(("kind", "compression"), [
    ("ros1", "lz4"), ("ros1", "bz2"), ("sqlite3", "message"), ("sqlite3", "file"),
    ("mcap", "message"), ("mcap", "storage"), ("mcap-file", "storage")])
def test_compressed_bags(tmp_path: Path, kind: str, compression: str) -> None:
    """Compressed chunks, files and messages are read as they are."""
    t = np.arange(300) * 1e-3
    q, qd, _ = motion(t)
    messages = [Message(T0 + k * 10**6, T0 + k * 10**6, NAMES, q[k], qd[k]) for k in range(300)]
    got = read_bag(str(write_messages(bag_path(tmp_path, kind), kind, messages, compression)),
                   NAMES)
    np.testing.assert_array_equal(got.position, q)
    np.testing.assert_array_equal(got.velocity, qd)


def test_batches_change_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Messages decoded in many small batches give the arrays one batch gives."""
    t = np.arange(1000) * 1e-3
    q, qd, _ = motion(t)
    path = str(write_joint_state_bag(tmp_path / "run.mcap", "mcap-file", t, NAMES, q, qd))
    whole = read_bag(path, NAMES)
    monkeypatch.setattr(bags, "BATCH", 37)
    pieces = read_bag(path, NAMES)
    np.testing.assert_array_equal(pieces.position, whole.position)
    np.testing.assert_array_equal(pieces.velocity, qd)


def test_empty_velocity_and_effort_give_none(tmp_path: Path, kind: str) -> None:
    """A driver that publishes positions only: no velocity, no effort."""
    t = np.arange(10) * 1e-2
    q, _, _ = motion(t)
    got = read_bag(str(write_joint_state_bag(bag_path(tmp_path, kind), kind, t, NAMES, q)),
                   NAMES)
    assert got.velocity is None and got.effort is None
    np.testing.assert_array_equal(got.position, q)


def test_robot_order_and_extra_joints(tmp_path: Path) -> None:
    """Columns follow the robot's joints; joints the robot lacks are ignored."""
    t = np.arange(20) * 1e-3
    q, _, _ = motion(t)
    path = write_joint_state_bag(tmp_path / "b.mcap", "mcap-file", t, NAMES, q)
    got = read_bag(str(path), ["joint3", "joint1"])
    np.testing.assert_array_equal(got.position, q[:, [2, 0]])


def test_missing_joint_is_an_error(tmp_path: Path) -> None:
    """A robot joint no message carries is an error listing what the bag has."""
    t = np.arange(5) * 1e-3
    path = str(write_joint_state_bag(tmp_path / "b.bag", "ros1", t, NAMES, motion(t)[0]))
    with pytest.raises(InputError, match=r"b.bag: /joint_states: no joint elbow in the joint "
                                         r"states \(hint: they carry joint1, joint2"):
        read_bag(path, ["joint1", "elbow"])


@pytest.mark.parametrize("fast", [True, False])
def test_name_order_changing_between_messages(tmp_path: Path, kind: str, fast: bool) -> None:
    """Messages whose names come in another order each time are matched by name."""
    t = np.arange(200) * 1e-3
    q, qd, _ = motion(t)
    rng = np.random.default_rng(1)
    messages = []
    for k in range(len(t)):
        p = rng.permutation(7)
        messages.append(Message(T0 + k * 10**6 + 5, T0 + k * 10**6, [NAMES[i] for i in p],
                                q[k, p], qd[k, p]))
    got = read_bag(str(write_messages(bag_path(tmp_path, kind), kind, messages)), NAMES,
                   fast=fast)
    np.testing.assert_array_equal(got.position, q)
    np.testing.assert_array_equal(got.velocity, qd)


def test_two_drivers_with_the_same_stamps_merge_exactly(tmp_path: Path, kind: str) -> None:
    """Arm and hand in separate messages with equal stamps give exact rows."""
    t = np.arange(300) * 1e-3
    q, qd, _ = motion(t)
    arm, hand = list(range(5)), [5, 6]
    messages = []
    for k in range(len(t)):
        stamp = T0 + k * 10**6
        messages.append(Message(stamp + 10, stamp, [NAMES[i] for i in arm], q[k, arm],
                                qd[k, arm]))
        messages.append(Message(stamp + 20, stamp, [NAMES[i] for i in hand], q[k, hand],
                                qd[k, hand]))
    got = read_bag(str(write_messages(bag_path(tmp_path, kind), kind, messages)), NAMES)
    np.testing.assert_array_equal(got.position, q)
    np.testing.assert_array_equal(got.velocity, qd)
    assert any("merged by time" in x for x in got.notes)


def test_two_drivers_with_offset_stamps_are_interpolated(tmp_path: Path) -> None:
    """A hand at 500 Hz, 0.3 ms after a 1 kHz arm, is interpolated onto the arm's times."""
    t_arm = np.arange(1000) * 1e-3
    t_hand = np.arange(500) * 2e-3 + 0.3e-3
    q_arm, q_hand = motion(t_arm)[0], motion(t_hand)[0]
    messages = [Message(T0 + round(s * 1e9) + 1, T0 + round(s * 1e9), NAMES[:5], q_arm[k, :5])
                for k, s in enumerate(t_arm)]
    messages += [Message(T0 + round(s * 1e9) + 1, T0 + round(s * 1e9), NAMES[5:],
                         q_hand[k, 5:]) for k, s in enumerate(t_hand)]
    messages.sort(key=lambda m: m.receive_ns)
    got = read_bag(str(write_messages(tmp_path / "r.bag", "ros1", messages)), NAMES)
    assert any("interpolated linearly" in x for x in got.notes)
    expected = t_arm[(t_arm >= t_hand[0]) & (t_arm <= t_hand[-1])]
    np.testing.assert_allclose(got.t, expected - expected[0], atol=1e-12)
    exact, _, acceleration = motion(expected)
    np.testing.assert_array_equal(got.position[:, :5], exact[:, :5])
    bound = (2e-3) ** 2 / 8 * np.abs(acceleration[:, 5:]).max(axis=0)  # h²/8·max|q̈|
    assert (np.abs(got.position[:, 5:] - exact[:, 5:]).max(axis=0) <= bound * 1.01).all()


def test_zero_stamps_fall_back_to_receive_time(tmp_path: Path, kind: str) -> None:
    """A driver that does not stamp: the receive times are used, and the notes say so."""
    t = np.arange(50) * 1e-3
    path = write_joint_state_bag(bag_path(tmp_path, kind), kind, t, NAMES, motion(t)[0],
                                 stamps=False)
    got = read_bag(str(path), NAMES)
    np.testing.assert_allclose(got.t, t, atol=1e-12)
    assert any("receive times are used" in x for x in got.notes)
    assert any("t = 0 is the receive time" in x for x in got.notes)


def test_some_zero_stamps_are_an_error(tmp_path: Path) -> None:
    """Stamps 0 in some messages only are an error; --time-source receive reads them."""
    q = motion(np.arange(5) * 1e-3)[0]
    messages = [Message(T0 + k * 10**6, 0 if k == 2 else T0 + k * 10**6, NAMES, q[k])
                for k in range(5)]
    path = str(write_messages(tmp_path / "b.mcap", "mcap-file", messages))
    with pytest.raises(InputError, match=r"1 of 5 messages have header stamp 0 \(first: "
                                         r"message 3\) \(hint: .*--time-source receive"):
        read_bag(path, NAMES)
    assert len(read_bag(path, NAMES, time="receive").t) == 5


def test_out_of_order_stamps_are_sorted(tmp_path: Path, kind: str) -> None:
    """A message received after its successor is put back in stamp order."""
    q = motion(np.arange(100) * 1e-3)[0]
    order = np.arange(100)
    order[10], order[11] = 11, 10
    messages = [Message(T0 + i * 10**6, T0 + k * 10**6, NAMES, q[k])
                for i, k in enumerate(order)]
    got = read_bag(str(write_messages(bag_path(tmp_path, kind), kind, messages)), NAMES)
    np.testing.assert_array_equal(got.position, q)
    assert any("sorted by stamp" in x for x in got.notes)


def test_clock_jump_back_is_an_error(tmp_path: Path) -> None:
    """Stamps that go back by seconds are a clock reset, not a late message."""
    q = motion(np.arange(4) * 1e-3)[0]
    stamps = [T0, T0 + 10**6, T0 - 5 * 10**9, T0 - 5 * 10**9 + 10**6]
    messages = [Message(T0 + k * 10**6, s, NAMES, q[k]) for k, s in enumerate(stamps)]
    with pytest.raises(InputError, match=r"header stamps jump back by 5.001 s at message 3"):
        read_bag(str(write_messages(tmp_path / "b", "sqlite3", messages)), NAMES)


def test_duplicates_are_dropped_conflicts_are_errors(tmp_path: Path) -> None:
    """A message recorded twice counts once; two values at one time are an error."""
    q = motion(np.arange(3) * 1e-3)[0]
    same = [Message(T0 + k, T0 + (k // 2) * 10**6, NAMES, q[k // 2]) for k in range(6)]
    np.testing.assert_array_equal(
        read_bag(str(write_messages(tmp_path / "a.bag", "ros1", same)), NAMES).position, q)
    clash = [Message(T0, T0, NAMES, q[0]), Message(T0 + 1, T0, NAMES, q[1])]
    with pytest.raises(InputError, match=r"joint 'joint1' has two positions .* at the same"):
        read_bag(str(write_messages(tmp_path / "b.bag", "ros1", clash)), NAMES)


def test_nan_position_is_an_error_nan_velocity_drops_the_column(tmp_path: Path) -> None:
    """A NaN velocity of one joint leaves its column NaN (derived); a NaN position is an
    error naming joint and message."""
    t = np.arange(5) * 1e-3
    q, qd, _ = motion(t)
    qd[:, 3] = np.nan
    got = read_bag(str(write_joint_state_bag(tmp_path / "a.mcap", "mcap-file", t, NAMES, q,
                                             qd)), NAMES)
    assert got.velocity is not None and np.isnan(got.velocity[:, 3]).all()
    np.testing.assert_array_equal(np.delete(got.velocity, 3, axis=1), np.delete(qd, 3, axis=1))
    q[2, 1] = np.nan
    with pytest.raises(InputError, match=r"joint 'joint2': position nan in message 3"):
        read_bag(str(write_joint_state_bag(tmp_path / "b.mcap", "mcap-file", t, NAMES, q)),
                 NAMES)


def test_velocity_in_some_messages_only_is_not_used(tmp_path: Path) -> None:
    """Velocities given every other message are dropped (derived), with a note."""
    q, qd, _ = motion(np.arange(4) * 1e-3)
    messages = [Message(T0 + k * 10**6, T0 + k * 10**6, NAMES, q[k], qd[k] if k % 2 else ())
                for k in range(4)]
    got = read_bag(str(write_messages(tmp_path / "a", "mcap", messages)), NAMES)
    assert got.velocity is None
    assert any("velocity missing" in x for x in got.notes)


def test_wrong_array_size_is_an_error(tmp_path: Path) -> None:
    """Six positions for seven names is an error naming the message."""
    messages = [Message(T0, T0, NAMES, np.zeros(6))]
    with pytest.raises(InputError, match=r"message 1 \(received .*\): 7 joint names but 6 "
                                         "positions"):
        read_bag(str(write_messages(tmp_path / "a", "sqlite3", messages)), NAMES)


def test_topic_choice(tmp_path: Path, kind: str) -> None:
    """The only JointState topic is the default; others are named in the errors."""
    q = motion(np.arange(3) * 1e-3)[0]
    one = [Message(T0 + k, T0 + k, NAMES, q[k]) for k in range(3)] + [Other(T0 + 5)]
    path = str(write_messages(bag_path(tmp_path, kind), kind, one))
    assert len(read_bag(path, NAMES).t) == 3
    with pytest.raises(InputError, match=r"topic /chatter is std_msgs/msg/String, not "):
        read_bag(path, NAMES, topic="/chatter")
    with pytest.raises(InputError, match=r"no topic /nope \(hint: JointState topics: "
                                         r"/joint_states"):
        read_bag(path, NAMES, topic="/nope")
    two = [*one, Message(T0 + 9, T0 + 9, NAMES, q[0], topic="/hand/joint_states")]
    other = str(write_messages(tmp_path / ("2" + bag_path(tmp_path, kind).name), kind, two))
    with pytest.raises(InputError, match=r"2 JointState topics: /hand/joint_states \(sensor_"
                                         r"msgs/msg/JointState, 1 message\), /joint_states "
                                         r".*choose one with --topic"):
        read_bag(other, NAMES)
    assert len(read_bag(other, NAMES, topic="/hand/joint_states").t) == 1
    none = str(write_messages(tmp_path / ("3" + bag_path(tmp_path, kind).name), kind,
                              [Other(T0)]))
    with pytest.raises(InputError, match=r"no sensor_msgs/msg/JointState topic \(hint: "
                                         "topics: /chatter"):
        read_bag(none, NAMES)


def test_path_errors(tmp_path: Path) -> None:
    """Missing, mistaken, misnamed and broken bags are input errors naming the path."""
    with pytest.raises(InputError, match="no such file or folder"):
        read_bag(str(tmp_path / "missing.mcap"), NAMES)
    folder = tmp_path / "copy"
    folder.mkdir()
    (folder / "copy_0.mcap").write_bytes(b"")
    with pytest.raises(InputError, match=r"without metadata.yaml .*give the storage file"):
        read_bag(str(folder), NAMES)
    with pytest.raises(InputError, match=r"give the rosbag2 folder, not its metadata.yaml"):
        read_bag(str(folder / "metadata.yaml"), NAMES)
    (tmp_path / "LOUD.MCAP").write_bytes(b"")
    with pytest.raises(InputError, match=r"lower-case suffixes \(hint: rename it to LOUD.mcap"):
        read_bag(str(tmp_path / "LOUD.MCAP"), NAMES)
    (tmp_path / "broken.mcap").write_bytes(b"\x89MCAP0\r\nnot really")
    with pytest.raises(InputError, match=r"broken.mcap: ends after 18 bytes without MCAP's"):
        read_bag(str(tmp_path / "broken.mcap"), NAMES)
    (tmp_path / "broken.mcap").write_bytes(b"\x89MCAP0\r\n" + b"not really" * 9
                                           + b"\x89MCAP0\r\n")
    with pytest.raises(InputError, match=r"broken.mcap: cannot read the bag: "):
        read_bag(str(tmp_path / "broken.mcap"), NAMES)
    (tmp_path / "broken.bag").write_bytes(b"#ROSBAG V2.0\n" + b"\0" * 20)
    with pytest.raises(InputError, match=r"broken.bag: cannot read the bag: "):
        read_bag(str(tmp_path / "broken.bag"), NAMES)


def test_too_many_messages_are_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A topic over the message limit is refused before it is read."""
    t = np.arange(20) * 1e-3
    path = str(write_joint_state_bag(tmp_path / "b", "sqlite3", t, NAMES, motion(t)[0]))
    monkeypatch.setattr(bags, "MAX_MESSAGES", 10)
    with pytest.raises(InputError, match=r"/joint_states has 20 messages; robodyn reads at "
                                         r"most 10 \(hint: cut the bag"):
        read_bag(path, NAMES)


def test_layouts_that_vary_use_the_fast_path_per_layout(tmp_path: Path) -> None:
    """Messages with three frame_id lengths decode the same on both paths."""
    t = np.arange(30) * 1e-3
    q, qd, _ = motion(t)
    messages = [Message(T0 + k * 10**6, T0 + k * 10**6, NAMES, q[k], qd[k],
                        frame_id="x" * (k % 3)) for k in range(30)]
    for kind in ("sqlite3", "ros1"):
        path = str(write_messages(tmp_path / SUFFIX.get(kind, kind), kind, messages))
        fast, slow = read_bag(path, NAMES, fast=True), read_bag(path, NAMES, fast=False)
        np.testing.assert_array_equal(fast.position, slow.position)
        np.testing.assert_array_equal(fast.position, q)


def test_an_oversized_message_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A message larger than any joint state is refused, naming it."""
    t = np.arange(5) * 1e-3
    path = str(write_joint_state_bag(tmp_path / "b.mcap", "mcap-file", t, NAMES,
                                     motion(t)[0]))
    monkeypatch.setattr(bags, "MAX_MESSAGE_BYTES", 100)
    with pytest.raises(InputError, match=r"/joint_states: message 1 has \d+ bytes, more than "
                                         "the 100"):
        read_bag(path, NAMES)


def test_batches_by_bytes_change_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                         ) -> None:
    """Batches cut by size give the arrays one batch gives."""
    t = np.arange(300) * 1e-3
    q, qd, _ = motion(t)
    path = str(write_joint_state_bag(tmp_path / "b", "sqlite3", t, NAMES, q, qd))
    monkeypatch.setattr(bags, "BATCH_BYTES", 5000)
    got = read_bag(path, NAMES)
    np.testing.assert_array_equal(got.position, q)
    np.testing.assert_array_equal(got.velocity, qd)


@pytest.mark.parametrize("fast", [True, False])
def test_a_stamp_beyond_a_second_of_nanoseconds_is_an_error(tmp_path: Path, kind: str,
                                                            fast: bool) -> None:
    """nanosec ≥ 10⁹ is not a time: an error naming the message and the field."""
    messages = [Message(T0 + k * 10**6, T0 + k * 10**6, NAMES, np.zeros(7),
                        nanosec=3_000_000_000 if k == 4 else None) for k in range(10)]
    path = str(write_messages(bag_path(tmp_path, kind), kind, messages))
    with pytest.raises(InputError, match=r"/joint_states: message 5 \(received [0-9.]+ s\): "
                                         r"header stamp nanosec = 3000000000 is outside"):
        read_bag(path, NAMES, fast=fast)


def test_stamps_at_the_end_of_32_bit_seconds_are_read(tmp_path: Path, kind: str) -> None:
    """sec = 2³¹ − 1 (the last int32 second) with 1 ms steps: times exact, no overflow."""
    start = (2**31 - 1) * 10**9
    messages = [Message(start + k * 10**6, start + k * 10**6, NAMES, np.full(7, 0.1 * k))
                for k in range(20)]
    got = read_bag(str(write_messages(bag_path(tmp_path, kind), kind, messages)), NAMES)
    np.testing.assert_allclose(got.t, np.arange(20) * 1e-3, rtol=0, atol=1e-12)
    assert got.origin_ns == start


@pytest.mark.parametrize("mode", ["no-summary", "chunk-indexes-only"])
def test_mcap_without_message_indexes_reads_every_message(tmp_path: Path, mode: str) -> None:
    """An MCAP without a summary, or whose chunk indexes have no message indexes (mcap's
    Writer with index_types=CHUNK), reads all its messages (rosbags found none in the
    second: "topic /joint_states has no messages")."""
    t = np.arange(50) * 1e-3
    q, qd, _ = motion(t)
    path = write_joint_state_bag(tmp_path / "run.mcap", "mcap-file", t, NAMES, q, qd)
    got = read_bag(str(reindex_mcap(path, mode)), NAMES)
    np.testing.assert_array_equal(got.position, q)
    np.testing.assert_array_equal(got.velocity, qd)


def test_unindexed_mcap_out_of_log_time_order_reads(tmp_path: Path) -> None:
    """An MCAP without a summary whose messages are not in log-time order (valid MCAP;
    mcap's own reader reads it) is read and put in time order, even when the file's order
    jumps back by seconds (rosbags refused: "not in timestamp order")."""
    t = np.arange(4000) * 1e-3
    q = motion(t)[0]
    order = np.r_[2000:4000, 0:2000]  # the second half written first: 2 s back
    messages = [Message(T0 + int(k) * 10**6 + 1000, T0 + int(k) * 10**6, NAMES, q[k])
                for k in order]
    path = reindex_mcap(write_messages(tmp_path / "run.mcap", "mcap-file", messages),
                        "no-summary")
    for time in ("header", "receive"):
        got = read_bag(str(path), NAMES, time=time)
        np.testing.assert_array_equal(got.position, q)
        np.testing.assert_allclose(got.t, t, rtol=0, atol=1e-12)


def test_an_mcap_cut_short_is_refused_as_cut_short(tmp_path: Path) -> None:
    """An MCAP cut anywhere after its magic (mid-chunk, mid-summary, in the footer, right
    after the magic) is refused as a recording cut short, with the way to recover it
    (rosbags said "File end magic is invalid", or "ord() expected a character")."""
    t = np.arange(200) * 1e-3
    path = write_joint_state_bag(tmp_path / "run.mcap", "mcap-file", t, NAMES, motion(t)[0])
    data = path.read_bytes()
    for cut in (8, 20, len(data) // 2, len(data) - 60, len(data) - 20, len(data) - 1):
        short = tmp_path / f"cut{cut}.mcap"
        short.write_bytes(data[:cut])
        with pytest.raises(InputError, match=rf"cut{cut}\.mcap: ends after {cut} bytes without "
                                             r"MCAP's footer: a recording cut short .*hint: "
                                             r"`mcap recover"):
            read_bag(str(short), NAMES)


def test_a_ros1_bag_cut_short_is_refused_with_rosbag_reindex_as_the_way_out(tmp_path):
    """A ROS 1 bag cut anywhere after its first chunk (a recorder stopped before it wrote
    the index): one line saying the index is damaged, and `rosbag reindex` as the hint."""
    t = np.arange(200) * 0.01
    whole = write_joint_state_bag(tmp_path / "b.bag", "ros1", t, NAMES, motion(t)[0])
    data = whole.read_bytes()
    for share in (0.5, 0.9, 0.99):
        cut = tmp_path / f"cut{share}.bag"
        cut.write_bytes(data[:int(len(data) * share)])
        with pytest.raises(InputError, match="Bag index looks damaged") as refused:
            read_bag(str(cut), NAMES)
        assert refused.value.hint is not None
        assert f"rosbag reindex {cut}" in refused.value.hint
