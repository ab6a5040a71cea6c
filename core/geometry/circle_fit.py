"""Fitting a plane and a circle to 3D points: where turned points lie around an axis.

Points turned about an axis lie on a circle in a plane perpendicular to it; the
plane's normal is the axis direction and the circle's centre a point of the axis
(MATH.md sections 3 and 4). The plane comes from PCA (the direction of least
variance); the circle from an algebraic fit in the plane (Kåsa: linear least squares)
refined by geometric least squares (distances to the circle), which the algebraic
fit only approximates when the arc is short or the points noisy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.errors import DegenerateGeometry


@dataclass(frozen=True, eq=False)
class Circle3D:
    """A circle in space: `centre` (3,) mm, unit `normal` (3,), `radius_mm`; the RMS of
    the points' distances to it (`rms_mm`, in and out of the plane)."""

    centre: np.ndarray
    normal: np.ndarray
    radius_mm: float
    rms_mm: float


def fit_plane(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(centroid (3,), unit normal (3,)) of points (N, 3) by PCA; the sign is arbitrary."""
    points = np.asarray(points, float)
    centroid = points.mean(axis=0)
    _, s, vt = np.linalg.svd(points - centroid)
    if s.size < 2 or s[1] < 1e-9 * max(s[0], 1e-300):
        raise DegenerateGeometry("the points lie on a line: no plane through them is defined")
    return centroid, vt[2]


def fit_circle(points: np.ndarray) -> Circle3D:
    """The circle through points (N >= 3, 3) in space."""
    from scipy.optimize import least_squares

    points = np.asarray(points, float)
    if len(points) < 3:
        raise DegenerateGeometry(f"{len(points)} points: a circle needs at least 3")
    centroid, normal = fit_plane(points)
    e1 = np.linalg.svd(points - centroid)[2][0]
    e2 = np.cross(normal, e1)
    uv = np.column_stack([(points - centroid) @ e1, (points - centroid) @ e2])
    # algebraic: u^2 + v^2 = 2 a u + 2 b v + c
    design = np.column_stack([2 * uv, np.ones(len(uv))])
    (a, b, c), *_ = np.linalg.lstsq(design, (uv**2).sum(axis=1), rcond=None)
    radius = np.sqrt(max(c + a * a + b * b, 0.0))
    refined = least_squares(lambda p: np.hypot(uv[:, 0] - p[0], uv[:, 1] - p[1]) - p[2],
                            [a, b, radius], method="lm")
    a, b, radius = refined.x
    centre = centroid + a * e1 + b * e2
    out_of_plane = (points - centroid) @ normal
    in_plane = refined.fun
    rms = float(np.sqrt(np.mean(in_plane**2 + out_of_plane**2)))
    return Circle3D(centre, normal, float(abs(radius)), rms)
