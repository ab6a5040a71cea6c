"""The rigid motions that carry a target's points into the camera that sees them, each
with the analytic derivatives of its output with respect to its unknowns.

An observation's chain is a list of links applied in turn to the target's points (mm):
a pose placing them in an outer frame (`Placed`), the inverse of a camera's pose
bringing them into that camera (`Seen`), a turn about an axis by a reading plus its
error (`Turned`). The derivatives are at the current values (the blocks' changes zero,
see `core.procedures.adjustment.parameters`), one (N, 3, block size) array per block a
link depends on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.geometry.kinematics import rotation_about
from core.geometry.rotations import left_jacobian, skew
from core.procedures.adjustment.parameters import State


@dataclass(frozen=True)
class Placed:
    """x -> R x + t, the pose of block `key` (or a fixed pose when `key` is None)."""

    key: str | None
    fixed: object = None

    def pose(self, state: State):
        return state[self.key] if self.key is not None else self.fixed

    def apply(self, points: np.ndarray, state: State) -> np.ndarray:
        return self.pose(state).apply(points)

    def rotation(self, state: State) -> np.ndarray:
        return self.pose(state).R

    def derivatives(self, points: np.ndarray, state: State) -> list:
        if self.key is None:
            return []
        rotated = points @ self.pose(state).R.T
        out = np.zeros((len(points), 3, 6))
        out[:, :, :3] = -skew(rotated)
        out[:, :, 3:] = np.eye(3)
        return [(self.key, out)]


@dataclass(frozen=True)
class Seen:
    """x -> R^T (x - t): into the frame whose pose (in the outer frame) is block `key`."""

    key: str

    def apply(self, points: np.ndarray, state: State) -> np.ndarray:
        pose = state[self.key]
        return (points - pose.t) @ pose.R

    def rotation(self, state: State) -> np.ndarray:
        return state[self.key].R.T

    def derivatives(self, points: np.ndarray, state: State) -> list:
        pose = state[self.key]
        out = np.zeros((len(points), 3, 6))
        out[:, :, :3] = pose.R.T @ skew(points - pose.t)
        out[:, :, 3:] = -pose.R.T
        return [(self.key, out)]


@dataclass(frozen=True)
class Turned:
    """A turn about the axis of block `axis` by `sign` (+1 or -1) times a reading (deg)
    plus that reading's error, entry `index` of block `readings` (None: no error)."""

    axis: str
    reading_deg: float
    readings: str | None = None
    index: int = 0
    sign: float = 1.0

    def angle_rad(self, state: State) -> float:
        error = state[self.readings][self.index] if self.readings is not None else 0.0
        return self.sign * np.radians(self.reading_deg + error)

    def _rotation(self, state: State) -> np.ndarray:
        return rotation_about(state[self.axis].direction, self.angle_rad(state))

    def apply(self, points: np.ndarray, state: State) -> np.ndarray:
        axis = state[self.axis]
        return (points - axis.point_mm) @ self._rotation(state).T + axis.point_mm

    def rotation(self, state: State) -> np.ndarray:
        return self._rotation(state)

    def derivatives(self, points: np.ndarray, state: State) -> list:
        axis = state[self.axis]
        n, o = axis.direction, axis.point_mm
        e1, e2 = axis.across()
        angle = self.angle_rad(state)
        rotation = self._rotation(state)
        turned = (points - o) @ rotation.T  # R (q - o)
        # direction: the rotation vector w = angle n moves by angle e_k
        towards = -skew(turned) @ left_jacobian(angle * n)  # d(R v)/dw, (N, 3, 3)
        out = np.zeros((len(points), 3, 4))
        out[:, :, 0] = towards @ (angle * e1)
        out[:, :, 1] = towards @ (angle * e2)
        sideways = np.eye(3) - rotation  # the point: R (q - o) + o
        out[:, :, 2] = sideways @ e1
        out[:, :, 3] = sideways @ e2
        result = [(self.axis, out)]
        if self.readings is not None:
            along = turned @ skew(n).T * (self.sign * np.pi / 180)  # n × turned, per degree
            size = len(state[self.readings])
            reading = np.zeros((len(points), 3, size))
            reading[:, :, self.index] = along
            result.append((self.readings, reading))
        return result
