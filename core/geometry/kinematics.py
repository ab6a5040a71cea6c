"""Rigid motions of a rotating rig: poses, turning about an axis, the two-axis turntable.

Conventions (MATH.md section 2, FORMATS.md): lengths in mm, angles in degrees at the
interfaces and radians inside. A pose {R, t} of frame A in frame B maps
x_B = R @ x_A + t; it is named for what it places and where, `a_in_b`
(`board_in_camera`, `camera_in_world`), as the calibration file names them.

Turning by θ about the axis with unit direction n through the point o:
    Rot(n, o, θ): p -> R(n, θ) (p - o) + o,  i.e. {R(n, θ), (I - R(n, θ)) o}
The pan axis (reading α) is fixed to the base; the tilt axis (reading β, given at
α = 0) is carried by the pan stage. A body on the tilt stage at (α, β) has moved by
    M(α, β) = Rot(n1, o1, α) ∘ Rot(n2, o2, β).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np


def unit(v) -> np.ndarray:
    """The vector `v` scaled to length 1."""
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def rotation_about(direction: np.ndarray, angle_rad) -> np.ndarray:
    """The (3, 3) right-handed rotation by `angle_rad` about the unit vector `direction`;
    (..., 3, 3) for directions (..., 3) and angles (...) stacked (the joint adjustment
    turns every image of a sweep at once)."""
    n = np.asarray(direction, float)
    k = np.zeros(n.shape[:-1] + (3, 3))
    k[..., 0, 1], k[..., 0, 2] = -n[..., 2], n[..., 1]
    k[..., 1, 0], k[..., 1, 2] = n[..., 2], -n[..., 0]
    k[..., 2, 0], k[..., 2, 1] = -n[..., 1], n[..., 0]
    angle = np.asarray(angle_rad, float)[..., None, None]
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


@dataclass(frozen=True, eq=False)
class Pose:
    """A rigid transform x_B = R @ x_A + t (R (3, 3), t (3,) mm)."""

    R: np.ndarray
    t: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "R", np.asarray(self.R, float).reshape(3, 3))
        object.__setattr__(self, "t", np.asarray(self.t, float).reshape(3))

    @classmethod
    def identity(cls) -> Pose:
        return cls(np.eye(3), np.zeros(3))

    def apply(self, points: np.ndarray) -> np.ndarray:
        """Points (N, 3) or (3,) mapped from frame A into frame B."""
        return np.asarray(points, float) @ self.R.T + self.t

    def then(self, after: Pose) -> Pose:
        """`after` ∘ self: first this transform, then `after`."""
        return Pose(after.R @ self.R, after.R @ self.t + after.t)

    def inverse(self) -> Pose:
        return Pose(self.R.T, -self.R.T @ self.t)

    def to_spec(self) -> dict:
        return {"R": self.R.tolist(), "t": self.t.tolist()}

    def perturbed(self, change) -> Pose:
        """This pose changed by `change` = (rotation vector r (rad), translation d (mm)),
        both in its outer frame: R -> Rod(r) R, t -> t + d. Fits and covariances of poses
        use this parametrization."""
        change = np.asarray(change, float)
        angle = float(np.linalg.norm(change[:3]))
        turn = rotation_about(change[:3] / angle, angle) if angle > 0 else np.eye(3)
        return Pose(turn @ self.R, self.t + change[3:6])


@dataclass(frozen=True, eq=False)
class Axis:
    """A rotation axis: unit `direction` and any `point_mm` on it, in one frame."""

    direction: np.ndarray
    point_mm: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "direction", np.asarray(self.direction, float).reshape(3))
        object.__setattr__(self, "point_mm", np.asarray(self.point_mm, float).reshape(3))

    def motion(self, angle_deg: float) -> Pose:
        """Rot(n, o, θ) as a pose: where a body turned by `angle_deg` about this axis goes."""
        r = rotation_about(self.direction, np.radians(angle_deg))
        return Pose(r, (np.eye(3) - r) @ self.point_mm)

    def foot(self, point: np.ndarray) -> np.ndarray:
        """The point of the axis nearest to `point` (mm)."""
        p = np.asarray(point, float) - self.point_mm
        return self.point_mm + (p @ self.direction) * self.direction

    def distance_to(self, point: np.ndarray) -> float:
        return float(np.linalg.norm(np.asarray(point, float) - self.foot(point)))

    def moved(self, pose: Pose) -> Axis:
        """The same line written in another frame: `pose` maps this frame into that one."""
        return Axis(pose.R @ self.direction, pose.apply(self.point_mm))

    def across(self) -> tuple[np.ndarray, np.ndarray]:
        """Two unit vectors perpendicular to the axis and to each other (e1, and e2 = n ×
        e1): the directions in which every fit moves an axis, so that an axis's
        parameters and their covariances mean the same everywhere."""
        return self._across

    @functools.cached_property
    def _across(self) -> tuple[np.ndarray, np.ndarray]:
        n = self.direction
        e1 = unit(np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0]))
        return e1, np.cross(n, e1)

    def moved_across(self, change) -> Axis:
        """This axis with its direction turned towards change[0] e1 + change[1] e2 (rad)
        and its point moved by change[2] e1 + change[3] e2 (mm), (e1, e2) = `across()`."""
        e1, e2 = self.across()
        return Axis(unit(self.direction + change[0] * e1 + change[1] * e2),
                    self.point_mm + change[2] * e1 + change[3] * e2)

    def normalized(self) -> Axis:
        """Direction unit, point the foot of the perpendicular from the frame's origin."""
        return Axis(self.direction, self.foot(np.zeros(3)))

    def to_spec(self) -> dict:
        n = self.normalized()
        return {"direction": n.direction.tolist(), "point": n.point_mm.tolist()}


def turntable_motion(pan: Axis, tilt: Axis, pan_deg: float, tilt_deg: float) -> Pose:
    """M(α, β) = Rot(pan, α) ∘ Rot(tilt, β): the motion of a body on the tilt stage, with
    the tilt axis given at α = 0, in the frame both axes are written in."""
    return tilt.motion(tilt_deg).then(pan.motion(pan_deg))


def skew_angle_deg(a: Axis, b: Axis) -> float:
    """How far two axes are from perpendicular, in degrees (0 when perpendicular)."""
    return float(abs(90.0 - np.degrees(np.arccos(np.clip(abs(a.direction @ b.direction), 0,
                                                             1)))))


def miss_distance_mm(a: Axis, b: Axis) -> float:
    """The shortest distance between two axis lines (mm); 0 when they intersect."""
    cross = np.cross(a.direction, b.direction)
    gap = b.point_mm - a.point_mm
    if np.linalg.norm(cross) < 1e-12:
        return float(np.linalg.norm(np.cross(gap, a.direction)))
    return float(abs(gap @ cross) / np.linalg.norm(cross))
