"""τ(t), q̇(t) and power of a trajectory (and the measured τ) kept for plots, bounded.

A run of any length is folded into at most 2 × `points` buckets of consecutive rows;
each bucket keeps its first and last time and the smallest and largest value of every
joint's τ, q̇ and power τ·q̇ over its rows, so peaks survive decimation. While a run is
no longer than `points` rows each bucket is one row (the series is exact); beyond that,
neighbouring buckets are merged in pairs whenever their number passes 2 × `points`.
A run with measured torques also keeps "tau_measured" (NaN for joints without one), so
τ_meas can be drawn against the model's τ. `Bands` is the folding itself, for any
named per-joint quantities (a simulate run's q(t) and its target, for a report).
"""

from __future__ import annotations

import numpy as np

QUANTITIES = ("tau", "qd", "power")


class Bands:
    """Decimated min/max series of named per-joint quantities (SI), in bounded memory.

    Attributes:
        names: the joints, in the order of the columns.
        points: the number of buckets a plot should need (at most twice as many are kept).
        quantities: the names of the quantities, in the order `fold` takes them.
        rows: the rows folded in so far.
    """

    def __init__(self, names: list[str], points: int, quantities: tuple[str, ...]) -> None:
        if points < 1:
            raise ValueError("points must be at least 1")
        self.names = list(names)
        self.points = points
        self.quantities = quantities
        self.rows = 0
        self._size = 1  # rows per bucket
        width = len(self.quantities) * len(names)
        self._t = np.empty((0, 2))
        self._low = np.empty((0, width))
        self._high = np.empty((0, width))
        self._pending_t = np.empty(0)
        self._pending = np.empty((0, width))

    def fold(self, t: np.ndarray, parts: list[np.ndarray]) -> None:
        """Fold in rows: times (N,) [s] and one (N, n) array per quantity, in order."""
        values = np.concatenate(parts, axis=1)
        self.rows += len(t)
        rows_t = np.concatenate([self._pending_t, t])
        rows = np.concatenate([self._pending, values])
        full = len(rows_t) // self._size * self._size
        self._append(rows_t[:full], rows[:full], self._size)
        self._pending_t, self._pending = rows_t[full:], rows[full:]
        while len(self._t) > 2 * self.points:
            self._merge()

    def _append(self, t: np.ndarray, values: np.ndarray, size: int) -> None:
        if not len(t):
            return
        count = len(t) // size
        t = t.reshape(count, size)
        values = values.reshape(count, size, -1)
        self._t = np.concatenate([self._t, np.column_stack([t[:, 0], t[:, -1]])])
        self._low = np.concatenate([self._low, values.min(axis=1)])
        self._high = np.concatenate([self._high, values.max(axis=1)])

    def _merge(self) -> None:
        """Merge neighbouring buckets in pairs (an odd last one stays as it is)."""
        even = len(self._t) // 2 * 2
        t, low, high = self._t[:even], self._low[:even], self._high[:even]
        merged_t = np.column_stack([t[0::2, 0], t[1::2, 1]])
        merged_low = np.minimum(low[0::2], low[1::2])
        merged_high = np.maximum(high[0::2], high[1::2])
        self._t = np.concatenate([merged_t, self._t[even:]])
        self._low = np.concatenate([merged_low, self._low[even:]])
        self._high = np.concatenate([merged_high, self._high[even:]])
        self._size *= 2

    def _buckets(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every bucket, the rows still pending as one last bucket."""
        t, low, high = self._t, self._low, self._high
        if len(self._pending_t):
            t = np.concatenate([t, [[self._pending_t[0], self._pending_t[-1]]]])
            low = np.concatenate([low, self._pending.min(axis=0)[None]])
            high = np.concatenate([high, self._pending.max(axis=0)[None]])
        return t, low, high

    @property
    def exact(self) -> bool:
        """Whether every bucket is one row (nothing was decimated)."""
        return self._size == 1

    @property
    def time(self) -> np.ndarray:
        """The middle of each bucket [s], shape (B,)."""
        t = self._buckets()[0]
        return t.mean(axis=1)

    def band(self, quantity: str) -> tuple[np.ndarray, np.ndarray]:
        """The lowest and highest value per bucket of a quantity ("tau", "qd", "power",
        "tau_measured" of a `Series`), each (B, n)."""
        n = len(self.names)
        offset = self.quantities.index(quantity) * n
        _, low, high = self._buckets()
        return low[:, offset:offset + n], high[:, offset:offset + n]


class Series(Bands):
    """Decimated min/max series of τ [N·m] or [N], q̇ [rad/s] or [m/s] and power [W]
    (and the measured τ, when `measured`)."""

    def __init__(self, names: list[str], points: int = 1000, measured: bool = False) -> None:
        super().__init__(names, points, QUANTITIES + (("tau_measured",) if measured else ()))

    def add(self, t: np.ndarray, qd: np.ndarray, tau: np.ndarray,
            measured: np.ndarray | None = None) -> None:
        """Fold in rows: times (N,) [s], velocities and torques (N, n), and the measured
        torques (N, n) when the series keeps them."""
        parts = [tau, qd, tau * qd]
        if "tau_measured" in self.quantities:
            parts.append(np.full_like(tau, np.nan) if measured is None else measured)
        self.fold(t, parts)
