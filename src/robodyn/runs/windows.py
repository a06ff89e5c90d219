"""Trajectory chunks with their missing derivatives, computed on overlapping windows.

A file is read in pieces of rows; each piece becomes a `Chunk` whose derivatives are
computed on a window holding `context` rows of the neighbouring pieces either side
(3 for numpy.gradient, a Savitzky–Golay window less one for fits). Every derivative
depends only on rows within that reach, so each row gets the value a whole-file
computation gives, whatever the piece sizes.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from robodyn.runs.derivatives import Derivation, derive

Piece = tuple[np.ndarray, dict[str, np.ndarray]]  # (t, {"q": …, "qd": …, "tau": …})


@dataclass(frozen=True)
class Chunk:
    """Consecutive rows of a trajectory, SI.

    Attributes:
        t: times [s], shape (N,).
        q, qd, qdd: shape (N, n_joints), per joint.
        tau: measured torques (N, n_joints) [N·m] or [N], NaN for joints without one;
            None when the run has none.
        base: a floating base's poses (N, 7), x y z [m] and a unit quaternion x y z w
            (world axes), or None (held at the origin); base_rate, base_rate2: their
            first and second time derivatives, component by component.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray | None = None
    base: np.ndarray | None = None
    base_rate: np.ndarray | None = None
    base_rate2: np.ndarray | None = None


def context_rows(how: Derivation) -> int:
    """Rows of context either side that a window of `how` needs."""
    return how.context if how.method == "gradient" else max(how.samples - 1, 1)


def derived_chunks(pieces: Iterator[Piece], how: Derivation) -> Iterator[Chunk]:
    """The pieces as chunks, derivatives derived on overlapping windows.

    Args:
        pieces: consecutive rows (t, arrays): "q" always; "qd", "qdd" (NaN where missing)
            and "tau" when present.
        how: the derivation, with its window's sample count fixed.
    """
    context = context_rows(how)
    pending: list[Piece] = []
    previous: Piece | None = None
    for piece in _regrouped(pieces, context):
        pending.append(piece)
        if len(pending) == 2:
            yield _window(previous, pending[0], pending[1], how, context)
            previous = pending.pop(0)
    if pending:
        yield _window(previous, pending[0], None, how, context)


def _regrouped(pieces: Iterator[Piece], rows: int) -> Iterator[Piece]:
    """Pieces of at least `rows` rows (small ones merged), so windows can overlap."""
    held: list[Piece] = []
    for piece in pieces:
        held.append(piece)
        if sum(len(t) for t, _ in held) >= max(rows, 1):
            yield concatenate(held)
            held = []
    if held:
        yield concatenate(held)


def concatenate(parts: list[Piece]) -> Piece:
    """One piece of consecutive pieces."""
    if len(parts) == 1:
        return parts[0]
    t = np.concatenate([p[0] for p in parts])
    return t, {key: np.concatenate([p[1][key] for p in parts]) for key in parts[0][1]}


def _window(before: Piece | None, core: Piece, after: Piece | None, how: Derivation,
            context: int) -> Chunk:
    """The core piece's rows, derivatives computed with the neighbours' context rows."""
    t, arrays = core
    tau, base = arrays.get("tau"), arrays.get("base")
    need = [k for k in ("qd", "qdd") if k not in arrays or np.isnan(arrays[k]).any()]
    if not need and base is None:
        return Chunk(t, arrays["q"], arrays["qd"], arrays["qdd"], tau)
    left = 0 if before is None else min(context, len(before[0]))
    parts = ([] if before is None else [_rows(before, -left, None)]) + [core] + (
        [] if after is None else [_rows(after, 0, context)])
    window_t, window = concatenate(parts)
    rows = slice(left, left + len(t))
    if need:
        qd, qdd = derive(window_t, window["q"], window.get("qd"), window.get("qdd"), how)
        qd, qdd = qd[rows], qdd[rows]
    else:
        qd, qdd = arrays["qd"], arrays["qdd"]
    if base is None:
        return Chunk(t, arrays["q"], qd, qdd, tau)
    rate, rate2 = derive(window_t, window["base"], None, None, how)
    return Chunk(t, arrays["q"], qd, qdd, tau, base, rate[rows], rate2[rows])


def _rows(piece: Piece, start: int, stop: int | None) -> Piece:
    t, arrays = piece
    return t[start:stop], {key: value[start:stop] for key, value in arrays.items()}
