"""Merging decoded JointState groups into per-joint arrays, on hand-made groups: times
(stamps, receive times, given times), merging and interpolation against numpy.interp,
held-back joints, and the errors that name the message."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.errors import InputError
from robodyn.runs.joint_states import (
    MAX_SECONDS,
    Group,
    check_stamps,
    merge,
    seconds,
    stamp_problem,
)

S = 1_000_000_000  # ns per s


def _group(index, stamp, names, position, velocity=None, effort=None) -> Group:  # type: ignore[no-untyped-def]
    def array(values):  # type: ignore[no-untyped-def]
        return None if values is None else np.asarray(values, dtype=float)

    return Group(np.asarray(index), np.asarray(stamp, dtype=np.int64), tuple(names),
                 array(position), array(velocity), array(effort))


def _receive(count: int) -> np.ndarray:
    return (np.arange(count, dtype=np.int64) + 1) * S // 100


def test_stamp_problem_at_the_range_ends():
    """Seconds 0 … 2³² − 1 and nanoseconds 0 … 10⁹ − 1 are times; one past either
    end, or negative, is named."""
    assert stamp_problem(0, 0) is None and stamp_problem(MAX_SECONDS - 1, S - 1) is None
    assert stamp_problem(MAX_SECONDS, 0) == (
        f"header stamp sec = {MAX_SECONDS} is outside 0 … {MAX_SECONDS - 1}")
    assert stamp_problem(-1, 0) is not None
    assert stamp_problem(5, S) == "header stamp nanosec = 1000000000 is outside 0 … 999999999"


def test_check_stamps_names_the_first_bad_message():
    """The first bad stamp's message (1-based) and receive time are in the error."""
    with pytest.raises(InputError) as caught:
        check_stamps(np.array([1, 2, -3, -4]), np.array([0, 0, 0, 0]), np.array([5, 6, 7, 8]),
                     [0] * 7 + [1_500_000_000, 0])
    assert caught.value.message == ("message 8 (received 1.500000000 s): header stamp sec = "
                                    "-3 is outside 0 … 4294967295")
    check_stamps(np.array([1]), np.array([S - 1]), np.array([0]), [0])  # a time: no error


def test_one_group_gives_its_arrays_in_the_robots_order():
    """Columns in the order of `joints`, t from the first stamp, the time origin noted;
    a group without effort gives effort None."""
    t = np.array([10, 11, 12, 13]) * S // 10
    group = _group(range(4), t, ["b", "a"], [[1, 2], [3, 4], [5, 6], [7, 8]],
                   velocity=[[0.1, 0.2]] * 4)
    states = merge([group], _receive(4), ["a", "b"], "auto", {"a", "b"})
    np.testing.assert_array_equal(states.position, [[2, 1], [4, 3], [6, 5], [8, 7]])
    np.testing.assert_array_equal(states.velocity, [[0.2, 0.1]] * 4)
    np.testing.assert_allclose(states.t, [0, 0.1, 0.2, 0.3], rtol=0, atol=1e-15)
    assert states.effort is None and states.origin_ns == t[0]
    assert states.notes == ["t = 0 is the header stamp 1.000000000 s"]


def test_joints_in_separate_messages_at_the_same_times_merge_exactly():
    """Two drivers stamping alike: one row per time, both joints filled, a note."""
    t = np.arange(1, 4) * S
    groups = [_group([0, 2, 4], t, ["a"], [[1], [2], [3]]),
              _group([1, 3, 5], t, ["b"], [[-1], [-2], [-3]])]
    states = merge(groups, _receive(6), ["a", "b"], "header", {"a", "b"})
    np.testing.assert_array_equal(states.position, [[1, -1], [2, -2], [3, -3]])
    assert "6 messages give 3 distinct times: merged by time" in states.notes


def test_offset_joints_are_interpolated_onto_the_frequent_times():
    """Joint a at 0, 10, …, 90 ms; b at 5, 25, …, 85 ms (linear in t): b is
    numpy.interp'd onto a's times within the span both cover, and a note says so."""
    ta = np.arange(10) * 10_000_000 + S
    tb = np.arange(5) * 20_000_000 + 5_000_000 + S
    groups = [_group(range(10), ta, ["a"], (ta / S)[:, None]),
              _group(range(10, 15), tb, ["b"], (2 * tb / S)[:, None])]
    states = merge(groups, _receive(15), ["a", "b"], "header", {"a", "b"})
    base = ta[(ta >= tb[0]) & (ta <= tb[-1])]
    np.testing.assert_allclose(states.t, (base - base[0]) / S, atol=1e-15)
    np.testing.assert_allclose(states.position[:, 1], np.interp(base, tb, 2 * tb / S),
                               rtol=1e-14)
    np.testing.assert_allclose(states.position[:, 0], base / S, rtol=1e-14)
    assert any(n.startswith("joints b come in other messages: interpolated linearly onto "
                            f"the {len(base)} times") for n in states.notes)


def test_missing_joints_are_errors_unless_holdable():
    """A joint no message carries is an error listing what they carry; holdable, its
    column is NaN and it is `absent`; none of the joints is an error even then."""
    group = _group([0, 1], [S, 2 * S], ["a"], [[1], [2]])
    with pytest.raises(InputError) as caught:
        merge([group], _receive(2), ["a", "z"], "header", {"a", "extra"})
    assert caught.value.message == "no joint z in the joint states"
    assert caught.value.hint == "they carry a, extra"
    states = merge([group], _receive(2), ["z", "a"], "header", {"a"}, holdable=True)
    assert states.absent == ("z",)
    np.testing.assert_array_equal(states.position, [[np.nan, 1], [np.nan, 2]])
    with pytest.raises(InputError, match="no joints y, z in the joint states"):
        merge([group], _receive(2), ["y", "z"], "header", {"a"}, holdable=True)


def test_time_sources():
    """All stamps 0 under auto: receive times (noted); some 0: an error naming the first;
    "given": the times given, 0 allowed; out of order: sorted, noted; back > 1 s: error."""
    zero = _group(range(3), [0, 0, 0], ["a"], [[1], [2], [3]])
    states = merge([zero], _receive(3), ["a"], "auto", {"a"})
    assert states.origin_ns == _receive(3)[0] and states.notes[0].startswith("every header")
    some = _group(range(3), [S, 0, 3 * S], ["a"], [[1], [2], [3]])
    with pytest.raises(InputError, match=r"1 of 3 messages have header stamp 0 \(first: "
                                         r"message 2\)"):
        merge([some], _receive(3), ["a"], "auto", {"a"})
    given = merge([zero], np.array([0, 5, 10]), ["a"], "given", {"a"})
    assert given.t.tolist() == [0.0, 5e-9, 1e-8] and given.notes[-1].startswith(
        "t = 0 is the given t")
    shuffled = _group(range(3), [S, 3 * S, 2 * S], ["a"], [[1], [3], [2]])
    states = merge([shuffled], _receive(3), ["a"], "header", {"a"})
    assert states.position[:, 0].tolist() == [1, 2, 3]
    assert states.notes[0].startswith("1 messages have a header stamp earlier than the one "
                                      "before (by up to 1000.000 ms)")
    reset = _group(range(3), [5 * S, 6 * S, 4 * S], ["a"], [[1], [2], [3]])
    with pytest.raises(InputError, match=r"jump back by 2\.000 s at message 3"):
        merge([reset], _receive(3), ["a"], "header", {"a"})


def test_clashes_nan_positions_and_partial_velocities():
    """Two different positions at one time are an error, an exact duplicate is not; a
    NaN position is an error naming joint and message; a velocity missing in one
    sample leaves that joint's column NaN, noted."""
    dup = [_group([0, 1], [S, 2 * S], ["a"], [[1], [2]]), _group([2], [S], ["a"], [[1]])]
    assert merge(dup, _receive(3), ["a"], "header", {"a"}).position[:, 0].tolist() == [1, 2]
    clash = [_group([0, 1], [S, 2 * S], ["a"], [[1], [2]]), _group([2], [S], ["a"], [[1.5]])]
    with pytest.raises(InputError, match=r"joint 'a' has two positions \(1 and 1\.5\) at "
                                         r"the same time 1\.000000000 s"):
        merge(clash, _receive(3), ["a"], "header", {"a"})
    with pytest.raises(InputError, match=r"joint 'b': position nan in message 2"):
        merge([_group([0, 1], [S, 2 * S], ["a", "b"], [[1, 2], [3, np.nan]])], _receive(2),
              ["a", "b"], "header", {"a", "b"})
    partial = _group(range(3), [S, 2 * S, 3 * S], ["a", "b"], [[0, 0]] * 3,
                     velocity=[[1, 2], [1, np.nan], [1, 2]], effort=[[np.nan, np.nan]] * 3)
    states = merge([partial], _receive(3), ["a", "b"], "header", {"a", "b"})
    assert states.velocity[:, 0].tolist() == [1, 1, 1]  # type: ignore[index]
    assert np.isnan(states.velocity[:, 1]).all()  # type: ignore[index]
    assert states.effort is None
    assert "joint 'b': velocity missing or not finite in 1 of 3 samples: not used" in (
        states.notes)


def test_times_in_messages_are_the_exact_stamps():
    """A stamp of 1700000000.33 s is named as that, digit for digit, in a clash, a NaN
    position, a bad stamp and the time origin (ns / 1e9 printed 1700000000.329999924)."""
    stamp = 1_700_000_000 * S + 330_000_000
    assert seconds(stamp) == "1700000000.330000000" and seconds(-1) == "-0.000000001"
    clash = [_group([0, 1], [stamp, stamp], ["a"], [[1], [2]])]
    with pytest.raises(InputError, match=r"at the same time 1700000000\.330000000 s"):
        merge(clash, _receive(2), ["a"], "header", {"a"})
    with pytest.raises(InputError, match=r"message 2 \(t = 1700000000\.330000000 s\)"):
        merge([_group([0, 1], [stamp - S, stamp], ["a"], [[1], [np.nan]])], _receive(2),
              ["a"], "header", {"a"})
    with pytest.raises(InputError, match=r"message 1 \(received 1700000000\.330000000 s\)"):
        check_stamps(np.array([-1]), np.array([0]), np.array([0]), [stamp])
    states = merge([_group([0, 1], [stamp, stamp + S], ["a"], [[1], [2]])], _receive(2),
                   ["a"], "header", {"a"})
    assert "t = 0 is the header stamp 1700000000.330000000 s" in states.notes


def test_messages_of_none_of_the_joints_are_ignored_whatever_their_stamps():
    """Messages of other joints on the topic (a base's wheels: no group of the robot's
    joints) are dropped with a note; their stamps are neither read as 0 nor as a clock
    jump (they were uninitialised memory), and a zero stamp or jump among the robot's
    messages is still named by its message number."""
    arm = _group([0, 2, 4], [S, 2 * S, 3 * S], ["a"], [[1], [2], [3]])
    for _ in range(20):  # np.empty's memory differs from call to call
        states = merge([arm], _receive(5), ["a"], "header", {"a", "wheel"})
        assert states.position[:, 0].tolist() == [1, 2, 3]
        assert "2 messages carry none of the robot's joints: ignored" in states.notes
    zero = _group([0, 2, 4], [S, 0, 3 * S], ["a"], [[1], [2], [3]])
    with pytest.raises(InputError, match=r"1 of 3 messages have header stamp 0 "
                                         r"\(first: message 3\)"):
        merge([zero], _receive(5), ["a"], "header", {"a", "wheel"})
    back = _group([0, 2, 4], [5 * S, 6 * S, 2 * S], ["a"], [[1], [2], [3]])
    with pytest.raises(InputError, match=r"jump back by 4\.000 s at message 5 "):
        merge([back], _receive(5), ["a"], "header", {"a", "wheel"})


def test_a_clash_hints_by_what_the_times_are():
    """Two values of a joint at one time: with header stamps the hint is the receive
    times; with receive times it is not (they are in use), nor for a stream's own t."""
    clash = [_group([0, 1], [S, S], ["a"], [[1], [2]])]
    same = np.array([S, S], dtype=np.int64)
    with pytest.raises(InputError, match=r"two positions") as header:
        merge(clash, _receive(2), ["a"], "header", {"a"})
    assert "--time-source receive" in str(header.value.hint)
    with pytest.raises(InputError, match=r"two positions") as receive:
        merge(clash, same, ["a"], "receive", {"a"})
    assert "--time-source receive" not in str(receive.value.hint)
    assert "--time-source header" in str(receive.value.hint)
    with pytest.raises(InputError, match=r"two positions") as given:
        merge(clash, same, ["a"], "given", {"a"})
    assert given.value.hint == "give each t once"


def test_a_continuous_joint_in_other_messages_is_interpolated_through_its_wraps():
    """A continuous joint 'c' turning at 4 rad/s, wrapped into [−π, π) and sent at half
    the rate of 'a', 3 ms off: interpolated onto a's times it is the turning angle (mod
    2π), not a value between π and −π near 0 where it wraps; without `turns` (a
    revolute joint) its samples are taken as they are."""
    ms = S // 1000
    ta = np.arange(100) * 10 * ms
    tc = np.arange(50) * 20 * ms + 3 * ms
    angle = 4.0 * tc / S + 2.0
    wrapped = (angle + np.pi) % (2 * np.pi) - np.pi
    groups = [_group(np.arange(100), ta + S, ["a"], np.zeros((100, 1))),
              _group(np.arange(100, 150), tc + S, ["c"], wrapped[:, None])]
    receive = np.concatenate([ta, tc]) + S
    states = merge(groups, receive, ["a", "c"], "header", {"a", "c"}, turns={"c"})
    t = states.t + (states.origin_ns - S) / 1e9
    truth = 4.0 * t + 2.0
    np.testing.assert_allclose(np.cos(states.position[:, 1]), np.cos(truth), atol=1e-9)
    np.testing.assert_allclose(np.sin(states.position[:, 1]), np.sin(truth), atol=1e-9)
    plain = merge(groups, receive, ["a", "c"], "header", {"a", "c"})
    assert np.abs(np.cos(plain.position[:, 1]) - np.cos(truth)).max() > 0.5


def test_stamps_are_judged_in_receive_order_not_file_order():
    """Messages read in file order (an unindexed MCAP written out of log-time order) whose
    stamps go back by seconds in that order but not in receive order are no clock reset;
    a stamp going back in receive order still is one."""
    group = _group([0, 1, 2, 3], [3 * S, 4 * S, S, 2 * S], ["a"], [[3], [4], [1], [2]])
    receive = np.array([3, 4, 1, 2], dtype=np.int64) * S + 1000
    states = merge([group], receive, ["a"], "header", {"a"})
    assert states.position[:, 0].tolist() == [1, 2, 3, 4]
    reset = _group([0, 1, 2, 3], [3 * S, 4 * S, S, 2 * S], ["a"], [[3], [4], [1], [2]])
    with pytest.raises(InputError, match=r"jump back by 3\.000 s at message 3"):
        merge([reset], _receive(4), ["a"], "header", {"a"})
