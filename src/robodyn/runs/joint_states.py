"""sensor_msgs/JointState messages merged into arrays, one column per robot joint.

Messages (from a bag, or a stream of `ros2 topic echo` documents) arrive as groups that
share their joint names. They are matched to the robot's joints by name (extra joints
ignored, a missing one an error, or with `holdable` left for the caller to hold; none of
them an error always) and merged by time:

- Time is the header stamp; if every stamp is 0, the receive time (a note says so);
  some stamps 0 is an error; a stamp outside builtin_interfaces/Time's range (seconds
  0 … 2³² − 1, nanoseconds below 10⁹) is an error naming the message. Stamps out of
  order are sorted (a note); a jump back of more than 1 s from the message received
  before is an error (a clock reset), whatever order the file holds them in.
- Messages at one time are merged (two drivers that stamp alike); an exact duplicate is
  dropped, two different values of one joint at one time are an error.
- If some time lacks a joint, each joint is interpolated linearly onto the times of the
  most frequent set of joints, within the span all joints cover (a note says so).
- A NaN position is an error. A velocity or effort missing (or not finite) in any
  sample leaves that joint's column NaN: velocities are then derived from positions,
  and a joint without effort has no measured torque.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass, field

import numpy as np

from robodyn.errors import InputError
from robodyn.runs.turns import count_turns

CLOCK_JUMP_NS = 1_000_000_000  # a header stamp going back further than this is an error
MAX_SECONDS = 2**32  # a ROS time's seconds fit 32 bits (uint32 in ROS 1, int32 in ROS 2)
TIME_SOURCES = ("auto", "header", "receive")
_CLASH_HINTS = {  # what to do about two values of a joint at one time, by the time's source
    "header stamp": "use the receive times (--time-source receive) if stamps repeat",
    "receive time": "two messages received in the same nanosecond disagree: were two "
                    "recordings merged? use the header stamps (--time-source header)",
    "given t": "give each t once",
}


@dataclass
class Group:
    """Messages that carry the same joints, decoded.

    Attributes:
        index: their numbers in receive order, (m,).
        stamp: their header stamps [ns], int64 (m,).
        names: the robot joints they carry, in their arrays' order.
        position: (m, k) [rad] or [m]; velocity, effort: (m, k) or None when empty.
    """

    index: np.ndarray
    stamp: np.ndarray
    names: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray | None
    effort: np.ndarray | None


@dataclass
class JointStates:
    """A run of joint states, one column per robot joint, SI.

    Attributes:
        t: times [s] from the first sample, (N,).
        origin_ns: the first sample's time [ns] (stamp or receive time).
        position: (N, n); velocity, effort: (N, n) with NaN columns where not given, or
            None when no joint has one.
        notes: what merging did (interpolation, sorting, the time origin).
        absent: the joints no message carries (their columns NaN; `merge(holdable=True)`).
    """

    t: np.ndarray
    origin_ns: int
    position: np.ndarray
    velocity: np.ndarray | None
    effort: np.ndarray | None
    notes: list[str] = field(default_factory=list)
    absent: tuple[str, ...] = ()


def seconds(ns: int | np.integer) -> str:
    """A time [ns] as exact seconds, "1700000000.330000000" (ns / 1e9 in float64 would
    print 1700000000.329999924: a float holds only ~16 digits)."""
    ns = int(ns)
    sign, ns = ("-", -ns) if ns < 0 else ("", ns)
    return f"{sign}{ns // 1_000_000_000}.{ns % 1_000_000_000:09d}"


def stamp_problem(sec: int, nanosec: int) -> str | None:
    """What is wrong with a header stamp (seconds, nanoseconds), or None: seconds in
    0 … 2³² − 1, nanoseconds in 0 … 10⁹ − 1 (builtin_interfaces/Time)."""
    if not 0 <= sec < MAX_SECONDS:
        return f"header stamp sec = {sec} is outside 0 … {MAX_SECONDS - 1}"
    if not 0 <= nanosec < 1_000_000_000:
        return f"header stamp nanosec = {nanosec} is outside 0 … 999999999"
    return None


def check_stamps(sec: np.ndarray, nanosec: np.ndarray, index: np.ndarray,
                 receive: Sequence[int]) -> None:
    """Refuse a message whose header stamp is not a time (see `stamp_problem`).

    Args:
        sec, nanosec: the messages' stamps, as integers.
        index: their message numbers (0-based), for the error.
        receive: every message's receive time [ns].
    """
    bad = (sec < 0) | (sec >= MAX_SECONDS) | (nanosec < 0) | (nanosec >= 1_000_000_000)
    if bad.any():
        row = int(np.argmax(bad))
        message = int(index[row])
        raise InputError(f"message {message + 1} (received {seconds(receive[message])} s): "
                         f"{stamp_problem(int(sec[row]), int(nanosec[row]))}",
                         "a stamp is seconds and nanoseconds below one second since "
                         "the epoch: the recorder wrote something else")


def merge(groups: list[Group], receive: np.ndarray, joints: list[str], time: str,
          seen: set[str], holdable: bool = False, turns: Collection[str] = ()
          ) -> JointStates:
    """The messages' samples of `joints`, by time.

    Args:
        groups: the decoded messages.
        receive: every message's receive time [ns], in receive order (int64).
        joints: the robot's joint names, in the order of the columns wanted.
        time: "auto" (header stamp, or receive time when every stamp is 0), "header",
            "receive", or "given" (`receive` holds times the user wrote, 0 allowed).
        seen: every joint name the messages carry (for messages about missing joints).
        holdable: whether joints the messages never carry are allowed (their columns
            NaN, named in `JointStates.absent`, for the caller to hold); a run of none
            of the joints is an error still.
        turns: the continuous joints, whose angles are unwrapped (`runs.turns`) before
            they are interpolated onto other messages' times (a wrap read as motion
            would put a sample between π and −π near 0).

    Raises:
        InputError: a missing joint (any, or all when holdable), clashing values, a NaN
            position, a clock reset.
    """
    missing = [name for name in joints if name not in seen]
    if missing and (not holdable or len(missing) == len(joints)):
        shown = ", ".join(sorted(seen)[:20]) + (" …" if len(seen) > 20 else "")
        raise InputError(f"no joint{'s' * (len(missing) > 1)} {', '.join(missing[:12])}"
                         f"{' …' if len(missing) > 12 else ''} in the joint states",
                         f"they carry {shown or 'no joints'}")
    if not missing:
        return _merge(groups, receive, joints, time, turns)
    present = [name for name in joints if name in seen]
    states = _merge(groups, receive, present, time, turns)
    columns = [joints.index(name) for name in present]

    def widened(values: np.ndarray | None) -> np.ndarray | None:
        if values is None:
            return None
        out = np.full((len(values), len(joints)), np.nan)
        out[:, columns] = values
        return out

    return JointStates(states.t, states.origin_ns, widened(states.position),  # type: ignore[arg-type]
                       widened(states.velocity), widened(states.effort), states.notes,
                       tuple(missing))


def _merge(groups: list[Group], receive: np.ndarray, joints: list[str], time: str,
           turns: Collection[str] = ()) -> JointStates:
    """`merge` of joints that every one appears in some message."""
    notes: list[str] = []
    n, column = len(joints), {name: j for j, name in enumerate(joints)}
    stamps, source = _times(groups, receive, time, notes)
    total = len(receive)
    carried = np.zeros((total, n), dtype=bool)
    q = np.full((total, n), np.nan)
    qd = np.full((total, n), np.nan) if any(g.velocity is not None for g in groups) else None
    tau = np.full((total, n), np.nan) if any(g.effort is not None for g in groups) else None
    for group in groups:
        rows, cols = group.index[:, None], [column[name] for name in group.names]
        _finite_positions(group, joints, cols, stamps)
        q[rows, cols] = group.position
        carried[rows, cols] = True
        if qd is not None and group.velocity is not None:
            qd[rows, cols] = group.velocity
        if tau is not None and group.effort is not None:
            tau[rows, cols] = group.effort
    keep = carried.any(axis=1)
    if not keep.all():
        notes.append(f"{int((~keep).sum())} messages carry none of the robot's joints: "
                     "ignored")
    order = np.flatnonzero(keep)[np.argsort(stamps[keep], kind="stable")]
    times, starts = np.unique(stamps[order], return_index=True)
    q = _combine(q[order], starts, times, joints, "position", source)
    qd = None if qd is None else _combine(qd[order], starts, times, joints, "velocity", source)
    tau = None if tau is None else _combine(tau[order], starts, times, joints, "effort", source)
    have = np.logical_or.reduceat(carried[order], starts, axis=0)
    if len(times) < len(order):
        notes.append(f"{len(order)} messages give {len(times)} distinct times: merged by time")
    if not have.all():
        times, q, qd, tau = _interpolate(times, q, qd, tau, have, joints, notes, turns)
    qd = _given(qd, joints, "velocity", notes)
    tau = _given(tau, joints, "effort", notes)
    notes.append(f"t = 0 is the {source} {seconds(times[0])} s")
    return JointStates((times - times[0]).astype(np.float64) / 1e9, int(times[0]), q, qd, tau,
                       notes)


def _finite_positions(group: Group, joints: list[str], cols: list[int],
                      stamps: np.ndarray) -> None:
    bad = ~np.isfinite(group.position)
    if bad.any():
        row, col = map(int, np.argwhere(bad)[0])
        message = int(group.index[row])
        raise InputError(f"joint '{joints[cols[col]]}': position {group.position[row, col]} "
                         f"in message {message + 1} (t = {seconds(stamps[message])} s)",
                         "every position must be a number")


def _times(groups: list[Group], receive: np.ndarray, time: str, notes: list[str]
           ) -> tuple[np.ndarray, str]:
    """Each message's time [ns] (its stamp, or its receive time), and which it is.

    Only the stamps of messages in `groups` (those carrying some robot joint) are judged:
    the others (a mobile base's wheels on the same topic) are dropped by `_merge`, and
    their time is returned as 0."""
    if time in ("receive", "given"):
        return receive.copy(), "receive time" if time == "receive" else "given t"
    stamp = np.zeros(len(receive), dtype=np.int64)
    known = np.zeros(len(receive), dtype=bool)
    for group in groups:
        stamp[group.index] = group.stamp
        known[group.index] = True
    number = np.flatnonzero(known)  # the judged messages' numbers (0-based), judged in
    number = number[np.argsort(receive[number], kind="stable")]  # receive order (not a file's)
    zero = stamp[number] == 0
    if time == "auto" and zero.all():
        notes.append("every header stamp is 0: the receive times are used")
        return receive.copy(), "receive time"
    if zero.any():
        first = int(number[np.argmax(zero)])
        raise InputError(f"{int(zero.sum())} of {len(zero)} messages have header stamp 0 "
                         f"(first: message {first + 1})",
                         "use the receive times (--time-source receive)")
    steps = np.diff(stamp[number])
    if (steps < 0).any():
        worst = int(np.argmin(steps))
        if -steps[worst] > CLOCK_JUMP_NS:
            raise InputError(f"header stamps jump back by {-steps[worst] / 1e9:.3f} s at "
                             f"message {int(number[worst + 1]) + 1} (a clock reset?)",
                             "use --time-source receive, or cut the bag")
        notes.append(f"{int((steps < 0).sum())} messages have a header stamp earlier than the "
                     f"one before (by up to {-steps[worst] / 1e6:.3f} ms): sorted by stamp")
    return stamp, "header stamp"


def _combine(values: np.ndarray, starts: np.ndarray, times: np.ndarray, joints: list[str],
             what: str, source: str = "header stamp") -> np.ndarray:
    """Rows of equal time merged (NaN: not carried); two different values are an error,
    its hint chosen by what the times are (`source`, as `_times` names it)."""
    high = np.fmax.reduceat(values, starts, axis=0)
    low = np.fmin.reduceat(values, starts, axis=0)
    clash = (high != low) & np.isfinite(high)
    if clash.any():
        row, col = map(int, np.argwhere(clash)[0])
        raise InputError(f"joint '{joints[col]}' has two {what}s ({low[row, col]:g} and "
                         f"{high[row, col]:g}) at the same time {seconds(times[row])} s",
                         _CLASH_HINTS.get(source, _CLASH_HINTS["header stamp"]))
    return high


def _interpolate(times: np.ndarray, q: np.ndarray, qd: np.ndarray | None,
                 tau: np.ndarray | None, have: np.ndarray, joints: list[str],
                 notes: list[str], turns: Collection[str] = ()) -> tuple:
    """Each joint linearly interpolated onto the times of the most frequent joint set
    (a continuous joint's angles, in `turns`, unwrapped first)."""
    patterns, first, counts = np.unique(have, axis=0, return_index=True, return_counts=True)
    best = max(range(len(patterns)), key=lambda i: (counts[i], -first[i]))
    reference = (have >= patterns[best]).all(axis=1)
    low = max(times[have[:, j]][0] for j in range(len(joints)))
    high = min(times[have[:, j]][-1] for j in range(len(joints)))
    base = times[reference & (times >= low) & (times <= high)]
    if len(base) < 2:
        raise InputError("the joints come in separate messages whose times do not overlap")
    step = np.median(np.diff(base))
    out = [None if a is None else np.empty((len(base), len(joints))) for a in (q, qd, tau)]
    for j, name in enumerate(joints):
        own = have[:, j]
        gap = np.diff(times[own]).max(initial=0)
        if not patterns[best][j] and gap > 5 * step:
            notes.append(f"joint '{name}': samples up to {gap / 1e6:.3f} ms apart, "
                         f"interpolated linearly onto steps of {step / 1e6:.3f} ms")
        for source, target in zip((q, qd, tau), out, strict=True):
            if source is None or target is None:
                continue
            ok = own & np.isfinite(source[:, j])
            values = source[ok, j]
            if source is q and name in turns:
                values = count_turns(values[:, None], np.array([True]))[0][:, 0]
            target[:, j] = (np.interp(base, times[ok], values)
                            if ok.sum() == own.sum() else np.nan)
    others = [x for j, x in enumerate(joints) if not patterns[best][j]]
    dropped = int(reference.sum()) - len(base)
    notes.append(f"joints {', '.join(others)} come in other messages: interpolated linearly "
                 f"onto the {len(base)} times of the messages carrying "
                 f"{', '.join(x for j, x in enumerate(joints) if patterns[best][j])}"
                 + (f"; {dropped} samples outside the common span dropped" if dropped else ""))
    return base, out[0], out[1], out[2]


def _given(values: np.ndarray | None, joints: list[str], what: str, notes: list[str]
           ) -> np.ndarray | None:
    """Columns not finite in every sample become NaN; None when no joint has one."""
    if values is None:
        return None
    finite = np.isfinite(values)
    for j in range(len(joints)):
        if finite[:, j].any() and not finite[:, j].all():
            notes.append(f"joint '{joints[j]}': {what} missing or not finite in "
                         f"{int((~finite[:, j]).sum())} of {len(values)} samples: not used")
    values[:, ~finite.all(axis=0)] = np.nan
    return None if np.isnan(values).all() else values
