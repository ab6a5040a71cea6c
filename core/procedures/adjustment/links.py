"""The rigid motions that carry a target's points into the camera that sees them, each
with the analytic derivatives of its output with respect to its unknowns.

An observation's chain is a list of links applied in turn to the target's points (mm):
a pose placing them in an outer frame (`Placed`), the inverse of a camera's pose
bringing them into that camera (`Seen`), a turn about an axis by a reading plus its
error (`Turned`). Every link is a rigid motion x -> R x + t of its input.

The joint adjustment evaluates the links of one place in the chains of many images at
once (`core.procedures.adjustment.problem`): `motions(links, state)` gives each link's R
(I, 3, 3) and t (I, 3) for I links of one kind (one an image), and
`derivatives(links, rotations, points, image, state, facing, onward)` the derivatives
of the pixels of the points (P, 3, mm) that enter them, point p entering link
`image[p]`, given `facing` (P, 2, 3), the pixels' derivatives with respect to the
link's output, and `onward` = facing R, with respect to its input: one (P, 2, count)
array for each of the link's `slots` (the columns `first` to `first + count` of one
block it depends on). A row f of `facing` takes a derivative [u]x of the output to
f [u]x = f x u. The derivatives are at the current values (the blocks' changes zero,
see `core.procedures.adjustment.parameters`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.geometry.kinematics import rotation_about
from core.geometry.rotations import left_jacobian
from core.procedures.adjustment.parameters import State


@dataclass(frozen=True)
class Slot:
    """Columns `first` to `first + count` of block `key`: what one of a link's
    derivative arrays is over."""

    key: str
    first: int
    count: int


class _Link:
    """What every kind of link does with its batched `motions`."""

    def apply(self, points: np.ndarray, state: State) -> np.ndarray:
        """Points (N, 3) carried by this link."""
        rotations, translations = self.motions([self], state)
        return points @ rotations[0].T + translations[0]


@dataclass(frozen=True)
class Placed(_Link):
    """x -> R x + t, the pose of block `key` (or a fixed pose when `key` is None)."""

    key: str | None
    fixed: object = None

    def pose(self, state: State):
        return state[self.key] if self.key is not None else self.fixed

    def slots(self) -> list[Slot]:
        return [] if self.key is None else [Slot(self.key, 0, 6)]

    @staticmethod
    def motions(links: list[Placed], state: State) -> tuple[np.ndarray, np.ndarray]:
        poses = [link.pose(state) for link in links]
        return np.stack([p.R for p in poses]), np.stack([p.t for p in poses])

    @staticmethod
    def derivatives(links: list[Placed], rotations: np.ndarray, points: np.ndarray,
                    image: np.ndarray, state: State, facing: np.ndarray,
                    onward: np.ndarray) -> list[np.ndarray]:
        if links[0].key is None:
            return []
        rotated = np.einsum("pij,pj->pi", rotations[image], points)  # R x
        # the output R x + t moves by -[R x]x r + d
        return [np.concatenate([np.cross(rotated[:, None, :], facing), facing], axis=2)]


@dataclass(frozen=True)
class Seen(_Link):
    """x -> R^T (x - t): into the frame whose pose (in the outer frame) is block `key`."""

    key: str

    def slots(self) -> list[Slot]:
        return [Slot(self.key, 0, 6)]

    @staticmethod
    def motions(links: list[Seen], state: State) -> tuple[np.ndarray, np.ndarray]:
        poses = [state[link.key] for link in links]
        inverse = np.stack([p.R.T for p in poses])
        return inverse, -np.einsum("iab,ib->ia", inverse, np.stack([p.t for p in poses]))

    @staticmethod
    def derivatives(links: list[Seen], rotations: np.ndarray, points: np.ndarray,
                    image: np.ndarray, state: State, facing: np.ndarray,
                    onward: np.ndarray) -> list[np.ndarray]:
        origins = np.stack([state[link.key].t for link in links])
        # the output R^T (x - t) moves by R^T [x - t]x r - R^T d
        return [np.concatenate([np.cross(onward, (points - origins[image])[:, None, :]),
                                -onward], axis=2)]


@dataclass(frozen=True)
class Turned(_Link):
    """A turn about the axis of block `axis` by `sign` (+1 or -1) times a reading (deg)
    plus that reading's error, entry `index` of block `readings` (None: no error)."""

    axis: str
    reading_deg: float
    readings: str | None = None
    index: int = 0
    sign: float = 1.0

    def slots(self) -> list[Slot]:
        return [Slot(self.axis, 0, 4)] + ([] if self.readings is None else
                                          [Slot(self.readings, self.index, 1)])

    def angle_rad(self, state: State) -> float:
        error = state[self.readings][self.index] if self.readings is not None else 0.0
        return self.sign * np.radians(self.reading_deg + error)

    @staticmethod
    def _turns(links: list[Turned], state: State):
        """The axes' directions and points (I, 3) and the angles (I,) rad."""
        axes = [state[link.axis] for link in links]
        return (np.stack([a.direction for a in axes]), np.stack([a.point_mm for a in axes]),
                np.array([link.angle_rad(state) for link in links]))

    @staticmethod
    def motions(links: list[Turned], state: State) -> tuple[np.ndarray, np.ndarray]:
        directions, points, angles = Turned._turns(links, state)
        rotations = rotation_about(directions, angles)
        return rotations, points - np.einsum("iab,ib->ia", rotations, points)

    @staticmethod
    def derivatives(links: list[Turned], rotations: np.ndarray, points: np.ndarray,
                    image: np.ndarray, state: State, facing: np.ndarray,
                    onward: np.ndarray) -> list[np.ndarray]:
        directions, origins, angles = Turned._turns(links, state)
        across = [state[link.axis].across() for link in links]
        e1 = np.stack([a[0] for a in across])
        e2 = np.stack([a[1] for a in across])
        turned = np.einsum("pij,pj->pi", rotations[image], points - origins[image])  # R (q - o)
        # the direction: the rotation vector w = angle n moves by angle e_k, so the point
        # R v by -[R v]x J_l(w) (angle e_k)
        spin = left_jacobian(angles[:, None] * directions)
        moves = [np.cross(np.einsum("iab,ib->ia", spin, angles[:, None] * e)[image], turned)
                 for e in (e1, e2)]
        # the point: R (q - o) + o moves by (I - R) e_k
        moves += [(e - np.einsum("iab,ib->ia", rotations, e))[image] for e in (e1, e2)]
        out = [np.einsum("pcj,pkj->pck", facing, np.stack(moves, axis=1))]
        if links[0].readings is not None:  # n x turned, per degree of the reading
            signs = np.array([link.sign for link in links]) * np.pi / 180
            along = np.cross(directions[image], turned) * signs[image, None]
            out.append(np.einsum("pcj,pj->pc", facing, along)[:, :, None])
        return out
