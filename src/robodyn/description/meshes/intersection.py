"""Whether a triangle surface intersects itself: two of its triangles crossing.

A closed surface whose triangles cross (two shells pushed into each other in one file,
a fold) bounds no single solid: the divergence theorem then counts the overlap twice,
or a region with the wrong sign, so its volume and inertia are not a body's.

Candidate pairs are the triangles sharing a cell of a uniform grid (cells the size of a
typical triangle's box), then whose axis-aligned boxes overlap; a pair crosses when an
edge of one passes strictly through the other (two triangles in general position meet
exactly when an edge of one pierces the other), judged by signs of scalar triple
products:

- the edge PQ has its ends strictly on both sides of the triangle UVW's plane, and
- the line PQ passes strictly inside UVW: its triple products with UV, VW, WU have one
  sign.

Touching is not crossing: triangles that share an edge are neighbours and skipped;
ones sharing a corner give zero products there (corners are welded first on the 1e-8
grid `surface.vertices` uses, so shared corners are bitwise equal); a product below
1e-9 of its factors' sizes counts as zero, so coplanar and grazing contacts are not
crossings. So an overlap whose every contact is degenerate (two shells whose faces
coincide, or whose edges meet exactly on each other's edges) is not found, nor shells
nested without touching: what is found is surfaces that pass through each other.
Everything is numpy, in chunks of pairs, so memory stays bounded.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from robodyn.description.meshes.surface import vertices

PAIR_CHUNK = 1_000_000  # candidate pairs tested at once
RELATIVE_ZERO = 1e-9  # a product below this share of its factors' sizes is 0
FILE_PRECISION = 2.0**-21  # coordinates as a float32 file holds them: ~8 ulps of the largest
TOUCH_SHARE = 1e-4  # a crossing shallower than this share of the mesh's size is a touch
ENTRIES_PER_TRIANGLE = 32  # grid cells per triangle, on average, at most


def self_intersection(triangles: np.ndarray) -> tuple[int, int] | None:
    """The first pair of crossing triangles (indices into `triangles`, (m, 3, 3)), or
    None when no two cross."""
    if len(triangles) < 2:
        return None
    points, faces = vertices(np.asarray(triangles, dtype=float))
    welded = points[faces]  # (m, 3, 3): shared corners bitwise equal
    mesh = _Mesh(welded, faces)
    for i, j in _candidates(mesh):
        found = mesh.first_crossing(i, j)
        if found is not None:
            return found
    return None


class _Mesh:
    """Per triangle, what the pair tests need: corners, plane normal, box, size."""

    def __init__(self, welded: np.ndarray, faces: np.ndarray) -> None:
        self.corners, self.faces = welded, faces
        self.low, self.high = welded.min(axis=1), welded.max(axis=1)
        self.normal = np.cross(welded[:, 1] - welded[:, 0], welded[:, 2] - welded[:, 0])
        edges = welded[:, [1, 2, 0]] - welded
        self.size = np.linalg.norm(edges, axis=2).max(axis=1)  # its longest edge
        # a position is known to the file's precision: an STL's float32 rounds each
        # coordinate, so a corner on another triangle's edge (a T-junction) may poke
        # through by that much; below it, sides and products count as zero
        # and a poke shallower than `TOUCH_SHARE` of the mesh's size (CAD parts meeting
        # within their tolerance) changes no mass property: a touch
        diagonal = float(np.linalg.norm(self.high.max(axis=0) - self.low.min(axis=0)))
        self.blur = max(FILE_PRECISION * float(np.abs(welded).max(initial=0.0)),
                        TOUCH_SHARE * diagonal)

    def first_crossing(self, i: np.ndarray, j: np.ndarray) -> tuple[int, int] | None:
        """The first pair (i[k], j[k]) whose triangles cross, or None."""
        keep = np.all((self.low[j] <= self.high[i]) & (self.low[i] <= self.high[j]), axis=1)
        i, j = i[keep], j[keep]
        shared = (self.faces[i][:, :, None] == self.faces[j][:, None, :]).any(axis=2)
        i, j = i[shared.sum(axis=1) < 2], j[shared.sum(axis=1) < 2]  # edge neighbours touch
        if not len(i):
            return None
        reach = self.size[i] + self.size[j]  # bounds every distance within the pair
        of_j = self._sides(i, j, reach)  # j's corners against i's plane
        of_i = self._sides(j, i, reach)
        apart = (np.abs(of_j.sum(axis=1)) == 3) | (np.abs(of_i.sum(axis=1)) == 3)
        flat = ~of_j.any(axis=1)  # coplanar: touching, not crossing
        maybe = ~apart & ~flat
        i, j, of_j, of_i, reach = i[maybe], j[maybe], of_j[maybe], of_i[maybe], reach[maybe]
        crossing = self._pierces(j, i, of_j, reach) | self._pierces(i, j, of_i, reach)
        if not crossing.any():
            return None
        k = int(np.argmax(crossing))
        a, b = sorted((int(i[k]), int(j[k])))
        return a, b

    def _sides(self, plane: np.ndarray, of: np.ndarray, reach: np.ndarray) -> np.ndarray:
        """(k, 3): the side (−1, 0, 1) of triangle `of`'s corners against `plane`'s."""
        offsets = self.corners[of] - self.corners[plane][:, None, 0]
        value = np.einsum("kd,kcd->kc", self.normal[plane], offsets)
        zero = np.linalg.norm(self.normal[plane], axis=1) * np.maximum(
            RELATIVE_ZERO * reach, self.blur)
        return np.where(np.abs(value) <= zero[:, None], 0, np.sign(value)).astype(np.int8)

    def _pierces(self, edges_of: np.ndarray, triangle: np.ndarray, sides: np.ndarray,
                 reach: np.ndarray) -> np.ndarray:
        """Per pair: whether an edge of `edges_of` (its corners' `sides` of the other's
        plane) passes strictly through `triangle`."""
        out = np.zeros(len(edges_of), dtype=bool)
        U, V, W = (self.corners[triangle][:, c] for c in range(3))
        zero = 3 * reach**2 * np.maximum(RELATIVE_ZERO * reach, self.blur)
        for start, stop in ((0, 1), (1, 2), (2, 0)):
            across = sides[:, start].astype(int) * sides[:, stop] < 0
            if not across.any():
                continue
            k = np.flatnonzero(across)
            P, Q = self.corners[edges_of[k], start], self.corners[edges_of[k], stop]
            signs = [_triple(P, Q, a[k], b[k], zero[k]) for a, b in ((U, V), (V, W), (W, U))]
            inside = ((signs[0] > 0) & (signs[1] > 0) & (signs[2] > 0)) | (
                (signs[0] < 0) & (signs[1] < 0) & (signs[2] < 0))
            out[k] |= inside
        return out


def _triple(P: np.ndarray, Q: np.ndarray, U: np.ndarray, V: np.ndarray,
            zero: np.ndarray) -> np.ndarray:
    """The sign of (Q − P) · ((U − P) × (V − P)): on which side of the line PQ the
    directed edge UV passes; 0 within `zero`."""
    value = np.einsum("kd,kd->k", Q - P, np.cross(U - P, V - P))
    return np.where(np.abs(value) <= zero, 0, np.sign(value))


def _candidates(mesh: _Mesh) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Chunks (i, j) of triangle pairs that may overlap: those sharing a cell of a
    uniform grid (cells the size of a typical triangle's box, doubled while the
    triangles would overlap more than `ENTRIES_PER_TRIANGLE` cells on average), each
    pair once per chunk."""
    low, high = mesh.low, mesh.high
    count = len(low)
    cell = float(np.median((high - low).max(axis=1)))
    if not cell > 0:
        cell = float((high.max(axis=0) - low.min(axis=0)).max()) or 1.0
    while True:  # cells doubled until the entries are linear in the triangles
        first = np.floor((low - low.min(axis=0)) / cell).astype(np.int64)
        last = np.floor((high - low.min(axis=0)) / cell).astype(np.int64)
        span = last - first + 1
        cells = span.prod(axis=1)
        if cells.sum() <= ENTRIES_PER_TRIANGLE * count:
            break
        cell *= 2
    # every (triangle, cell) it overlaps, as one integer key per cell
    owner = np.repeat(np.arange(count), cells)
    step = np.arange(len(owner)) - np.repeat(np.cumsum(cells) - cells, cells)
    sx, sy = span[owner, 0], span[owner, 1]
    offset = np.stack([step % sx, (step // sx) % sy, step // (sx * sy)], axis=1)
    where = first[owner] + offset
    dims = last.max(axis=0) + 1
    key = (where[:, 0] * dims[1] + where[:, 1]) * dims[2] + where[:, 2]
    order = np.argsort(key, kind="stable")
    key, owner = key[order], owner[order]
    bounds = np.flatnonzero(np.diff(key)) + 1
    ends = np.repeat(np.concatenate([bounds, [len(key)]]),
                     np.diff(np.concatenate([[0], bounds, [len(key)]])))
    after = ends - np.arange(len(key)) - 1  # later members of the same cell
    total = np.cumsum(after)
    first_member = 0
    while first_member < len(key):  # member a with each later member of its cell
        stop = int(np.searchsorted(total, (total[first_member - 1] if first_member else 0)
                                   + PAIR_CHUNK, side="right"))
        stop = min(max(stop, first_member + 1), len(key))
        counts = after[first_member:stop]
        a = np.repeat(np.arange(first_member, stop), counts)
        b = a + 1 + np.arange(len(a)) - np.repeat(np.cumsum(counts) - counts, counts)
        i, j = owner[a], owner[b]
        yield from _split(_distinct(np.minimum(i, j) * count + np.maximum(i, j)), count)
        first_member = stop


def _distinct(codes: np.ndarray) -> np.ndarray:
    """The distinct values, sorted (a sort: numpy's hashing unique is slower here)."""
    codes = np.sort(codes)
    return codes[np.concatenate([[True], codes[1:] != codes[:-1]])] if len(codes) else codes


def _split(pairs: np.ndarray, count: int) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Pair codes i·count + j as (i, j) chunks."""
    for chunk in range(0, len(pairs), PAIR_CHUNK):
        part = pairs[chunk:chunk + PAIR_CHUNK]
        yield part // count, part % count
