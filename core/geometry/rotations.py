"""Derivatives of rotations, for the analytic Jacobians of the joint adjustment.

A rotation is written R = exp([w]×) for a rotation vector w (rad); a small change δ of
w moves R to exp([J_l(w) δ]×) R, with J_l the left Jacobian of SO(3), so that the
point R v moves by -[R v]× J_l(w) δ.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def skew(v) -> np.ndarray:
    """[v]×, the matrix with [v]× u = v × u: (3, 3) for v (3,), (..., 3, 3) for v (..., 3)."""
    v = np.asarray(v, float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


SMALL_ANGLE = 1e-8


def left_jacobian(w) -> np.ndarray:
    """J_l(w) (3, 3) of the rotation vector `w` (rad); (..., 3, 3) for w (..., 3)."""
    w = np.asarray(w, float)
    angle = np.linalg.norm(w, axis=-1)[..., None, None]
    k = skew(w)
    small = angle < SMALL_ANGLE
    safe = np.where(small, 1.0, angle)
    first = np.where(small, 0.5, (1 - np.cos(safe)) / safe ** 2)
    second = np.where(small, 0.0, (safe - np.sin(safe)) / safe ** 3)
    return np.eye(3) + first * k + second * (k @ k)


def rotation_vector(rotation: np.ndarray) -> np.ndarray:
    """The rotation vector w (rad) of the rotation matrix (3, 3), exp([w]×) = rotation:
    exact down to the smallest angles (cv2.Rodrigues returns zero below about 1e-5 rad,
    too coarse for the differences of an adjustment)."""
    return Rotation.from_matrix(rotation).as_rotvec()
