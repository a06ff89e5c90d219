"""A simple collision check for excitation trajectories: links as chains of spheres.

Each link's collision primitives (spheres, boxes, cylinders of the URDF) are covered by
spheres in the link frame: a sphere by itself, a cylinder or box by spheres along its
longest axis that contain it. Pinocchio's frame placements put them in the world per
sample. A trajectory is clear when no moving link's spheres go below the ground (the
plane z = 0 of the world, gravity's floor) and no two links' spheres overlap, except
pairs that may: links carried by the same joint or by a joint and its parent, and pairs
that already overlap (or lie below the ground) at the reference configuration (the
middle of the joint ranges), which the URDF's shapes draw in contact. Collision meshes
are not checked (said so).

Memory is bounded whatever the file: a primitive gets at most `MAX_SPHERES_PER_SHAPE`
spheres (a longer one gets larger spheres: still a cover), a robot's primitives at most
`MAX_SPHERES` in all (beyond, nothing is checked and the summary says why; counted before
any sphere is made), and samples are judged in chunks of `CHUNK` sphere distances.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from robodyn.description.records import Geometry

if TYPE_CHECKING:
    from robodyn.model.robot_model import RobotModel

MAX_SPHERES_PER_SHAPE = 32  # a box or cylinder 32 times longer than wide gets larger ones
MAX_SPHERES = 2048  # a robot's covering spheres: 2 M pairs at the reference (anymal: 190)
CHUNK = 1_000_000  # sphere distances (or centres) held at once: ~24 MB a temporary


@dataclass(frozen=True)
class Spheres:
    """One link's covering spheres: centres (s, 3) [m] in the link frame, radii (s,) [m],
    the Pinocchio frame of the link and the joint that carries it."""

    link: str
    frame: int
    joint: int
    centres: np.ndarray
    radii: np.ndarray


def covering(shape: Geometry) -> tuple[np.ndarray, np.ndarray]:
    """Spheres (centres (s, 3) and radii [m], link frame) containing one primitive."""
    if shape.shape == "sphere":
        centres, radii = np.zeros((1, 3)), np.array([shape.size[0]])
    else:
        axis, length, across = _long_axis(shape)
        count = sphere_count(shape)
        along = -length / 2 + length * (np.arange(count) + 0.5) / count
        centres = np.zeros((count, 3))
        centres[:, axis] = along
        radii = np.full(count, np.hypot(across, length / (2 * count)))
    rotation, offset = shape.origin.rotation(), np.asarray(shape.origin.xyz, dtype=float)
    return centres @ rotation.T + offset, radii


def sphere_count(shape: Geometry) -> int:
    """How many spheres `covering` gives a primitive (counted before any is made): one for
    a sphere, else one per width along the longest axis, at most `MAX_SPHERES_PER_SHAPE`."""
    if shape.shape == "sphere":
        return 1
    _, length, across = _long_axis(shape)
    if not length / MAX_SPHERES_PER_SHAPE < across:  # also NaN
        return MAX_SPHERES_PER_SHAPE
    return max(1, int(np.ceil(length / across)))


def _long_axis(shape: Geometry) -> tuple[int, float, float]:
    """A box's or cylinder's longest axis (a cylinder's is its own, z), its length and the
    half-width across it [m] (a box's half-diagonal of the other two sides)."""
    if shape.shape == "cylinder":
        return 2, float(shape.size[1]), float(shape.size[0])
    extents = np.asarray(shape.size, dtype=float)
    axis = int(np.argmax(extents))
    return axis, float(extents[axis]), float(np.hypot(*np.delete(extents, axis)) / 2)


class Clearance:
    """The clearance function of a robot: positions (M, n) → one clearance [m] per
    checked link (ground) and pair (self-collision), each the least over the samples.

    Attributes:
        bodies: the links with primitive collision shapes.
        pairs: the link pairs checked; grounded: the links checked against the ground.
        skipped_meshes: links whose collision shapes include meshes (not checked).
    """

    def __init__(self, model: RobotModel, reference: np.ndarray) -> None:
        self.model = model
        self.data = model.model.createData()
        self.bodies: list[Spheres] = []
        self.skipped_meshes: list[str] = []
        self.too_many: int | None = None  # the covering spheres, when over MAX_SPHERES
        chosen = []
        for link in model.description.links:
            shapes = [g for g in link.geometries if g.role == "collision"]
            if any(g.shape == "mesh" for g in shapes):
                self.skipped_meshes.append(link.name)
            shapes = [g for g in shapes if g.shape in ("sphere", "box", "cylinder")]
            if shapes and model.model.existFrame(link.name, pin.FrameType.BODY):
                chosen.append((link, shapes))
        total = sum(sphere_count(g) for _, shapes in chosen for g in shapes)
        if total > MAX_SPHERES:
            self.too_many, chosen = total, []
        for link, shapes in chosen:
            frame = int(model.model.getFrameId(link.name, pin.FrameType.BODY))
            parts = [covering(g) for g in shapes]
            self.bodies.append(Spheres(link.name, frame, int(model.model.frames[frame].parentJoint),
                                       np.vstack([c for c, _ in parts]),
                                       np.concatenate([r for _, r in parts])))
        self._owner = np.concatenate([np.full(len(b.radii), k)
                                      for k, b in enumerate(self.bodies)] or [np.zeros(0, int)])
        self._radii = np.concatenate([b.radii for b in self.bodies] or [np.zeros(0)])
        # each sphere's centre in the frame of the joint that carries its link: a sample
        # needs the joints' placements only (fewer than the links: fixed ones share them)
        frames = model.model.frames
        in_joint = [b.centres @ frames[b.frame].placement.rotation.T
                    + frames[b.frame].placement.translation for b in self.bodies]
        self._in_joint = np.vstack(in_joint or [np.zeros((0, 3))])
        joints, carrier = np.unique(np.array([b.joint for b in self.bodies], dtype=int),
                                    return_inverse=True)
        self._joints = [int(j) for j in joints]  # Pinocchio's oMi takes Python ints
        self._carrier = carrier.reshape(-1)[self._owner] if len(self.bodies) else self._owner
        self._first_sphere = np.concatenate(
            [[0], np.cumsum([len(b.radii) for b in self.bodies])[:-1]]).astype(int)
        self._pairs_key: tuple[tuple[int, int], ...] | None = None
        self._pairs_spheres = (np.zeros(0, int), np.zeros(0, int), np.zeros(0, int))
        everything = [(i, k) for i in range(len(self.bodies)) for k in range(i)]
        ground, gaps = self._gaps(np.asarray(reference, dtype=float)[None, :], everything)
        parents = model.model.parents
        self.grounded = [i for i, b in enumerate(self.bodies)
                         if b.joint != 0 and ground[0, i] > 0]
        self.pairs = [(i, k) for (i, k), gap in zip(everything, gaps[0], strict=True)
                      if not _adjacent(self.bodies[i].joint, self.bodies[k].joint, parents)
                      and gap > 0]

    @property
    def spheres(self) -> int:
        """How many covering spheres the checked links have."""
        return len(self._radii)

    @property
    def checked(self) -> bool:
        """Whether anything is checked (links with primitives that can collide)."""
        return bool(self.grounded or self.pairs)

    def __call__(self, positions: np.ndarray) -> np.ndarray:
        least = np.full(len(self.grounded) + len(self.pairs), np.inf)
        for _, values in self._chunks(positions):
            least = np.minimum(least, values.min(axis=0))
        return least

    def per_sample(self, positions: np.ndarray) -> np.ndarray:
        """(M, C): each checked link's height above the ground and each checked pair's
        gap [m], at each sample."""
        return np.vstack([values for _, values in self._chunks(positions)])

    def _chunks(self, positions: np.ndarray) -> Iterator[tuple[int, np.ndarray]]:
        """(first sample, `per_sample` of the samples from it) over chunks of samples
        whose sphere distances (and centres) number at most `CHUNK`."""
        pairs = len(self._sphere_pairs(self.pairs)[0]) if self.pairs else 0
        widest = max(len(self._radii), pairs, 1)
        rows = max(1, CHUNK // widest)
        for start in range(0, max(len(positions), 1), rows):
            ground, gaps = self._gaps(positions[start:start + rows], self.pairs)
            yield start, np.hstack([ground[:, self.grounded], gaps])

    def gradient(self, positions: np.ndarray, step: float = 1e-7
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The clearances (C,), the sample each is reached at (C,), and their derivative
        by that sample's positions (C, n) [m/rad | 1] (central differences)."""
        values = self.per_sample(positions)
        where = values.argmin(axis=0)
        samples = np.unique(where)
        n = positions.shape[1]
        offsets = np.vstack([step * np.eye(n), -step * np.eye(n)])
        rows = (positions[samples][:, None, :] + offsets[None]).reshape(-1, n)
        moved = self.per_sample(rows).reshape(len(samples), 2, n, -1)
        slope = (moved[:, 0] - moved[:, 1]) / (2 * step)  # (U, n, C)
        lookup = np.searchsorted(samples, where)
        derivative = slope[lookup, :, np.arange(values.shape[1])]
        return values.min(axis=0), where, derivative

    def first_contact(self, t: np.ndarray, positions: np.ndarray) -> str | None:
        """The first sample's contact in words ("forearm_link and the ground at t = 2.3
        s"), or None when the run is clear."""
        for start, values in self._chunks(positions):
            hit = np.flatnonzero((values < 0).any(axis=1))
            if len(hit):
                return f"{self._touching(values[hit[0]])} at t = {t[start + hit[0]]:.4g} s"
        return None

    def _touching(self, values: np.ndarray) -> str:
        """The first clearance below 0 of one sample's (C,), in words."""
        index = int(np.flatnonzero(values < 0)[0])
        if index < len(self.grounded):
            return f"{self.bodies[self.grounded[index]].link} and the ground"
        i, k = self.pairs[index - len(self.grounded)]
        return f"{self.bodies[i].link} and {self.bodies[k].link}"

    def _world(self, positions: np.ndarray) -> np.ndarray:
        """Every sphere's centre (M, S, 3) [m] in the world at each sample."""
        model, data = self.model.model, self.data
        configurations = self.model.configurations(positions)
        placements = np.empty((configurations.shape[1], len(self._joints), 3, 4))
        for i, column in enumerate(configurations.T):
            pin.forwardKinematics(model, data, column)
            for k, joint in enumerate(self._joints):
                placements[i, k] = data.oMi[joint].homogeneous[:3]
        chosen = placements[:, self._carrier]
        return (np.einsum("mspq,sq->msp", chosen[..., :3], self._in_joint)
                + chosen[..., 3])

    def _gaps(self, positions: np.ndarray, pairs: list[tuple[int, int]]
              ) -> tuple[np.ndarray, np.ndarray]:
        """Per sample, each body's least height above the ground (M, bodies) and each
        pair's least gap (M, pairs) [m]."""
        count, M = len(self.bodies), len(positions)
        if not count:
            return np.zeros((M, 0)), np.zeros((M, len(pairs)))
        world = self._world(positions)
        low = world[:, :, 2] - self._radii
        ground = np.minimum.reduceat(low, self._first_sphere, axis=1)  # a body's are in a row
        gaps = np.full((M, len(pairs)), np.inf)
        if pairs:
            first, second, starts = self._sphere_pairs(pairs)
            step = world[:, first] - world[:, second]
            apart = np.sqrt(np.einsum("msp,msp->ms", step, step))
            apart -= self._radii[first] + self._radii[second]
            gaps = np.minimum.reduceat(apart, starts, axis=1)  # each pair's spheres in a row
        return ground, gaps

    def _sphere_pairs(self, pairs: list[tuple[int, int]]
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The sphere indices of body pairs, pair after pair, and where each pair's
        sphere pairs start (every body has a sphere); kept for the pairs last asked."""
        key = tuple(pairs)
        if self._pairs_key != key:  # a body's spheres are consecutive (`_owner`)
            counts = np.bincount(self._owner, minlength=len(self.bodies))
            offsets = np.concatenate([[0], np.cumsum(counts)[:-1]])
            i, k = np.array(pairs, dtype=int).reshape(-1, 2).T
            sizes = counts[i] * counts[k]
            starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
            within = np.arange(int(sizes.sum())) - np.repeat(starts, sizes)
            across = np.repeat(counts[k], sizes)
            self._pairs_key = key
            self._pairs_spheres = (np.repeat(offsets[i], sizes) + within // across,
                                   np.repeat(offsets[k], sizes) + within % across, starts)
        return self._pairs_spheres


def _adjacent(a: int, b: int, parents: list[int]) -> bool:
    """Whether two Pinocchio joints are the same or one is the other's parent."""
    return a == b or parents[a] == b or parents[b] == a
