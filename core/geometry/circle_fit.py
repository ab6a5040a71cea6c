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


CIRCLE_ITERATIONS = 50  # of the geometric fit; from the algebraic start 3 to 6 are usual
CIRCLE_TOLERANCE = 1e-9  # it stops when no step is longer, relative to the circle's size


def fit_circles(points: np.ndarray) -> list[Circle3D]:
    """The circle through each set of points (K sets, N >= 3 points, 3) in space, all
    sets fitted at once: numpy over the K sets where one scipy fit a circle cost 9 ms (the
    88 board points of an axis sweep: 0.8 s). Each set's plane by PCA, its circle in that
    plane by the algebraic fit refined by Gauss-Newton on the distances to the circle,
    a step halved where it would not lower a set's sum of squares."""
    points = np.asarray(points, float)
    if points.ndim != 3 or points.shape[1] < 3:
        raise DegenerateGeometry(f"{points.shape[-2]} points: a circle needs at least 3")
    centroid = points.mean(axis=1)
    centred = points - centroid[:, None]
    _, spread, axes = np.linalg.svd(centred, full_matrices=False)
    if np.any(spread[:, 1] < 1e-9 * np.maximum(spread[:, 0], 1e-300)):
        raise DegenerateGeometry("the points lie on a line: no plane through them is defined")
    e1, normal = axes[:, 0], axes[:, 2]
    e2 = np.cross(normal, e1)
    uv = np.stack([np.einsum("knj,kj->kn", centred, e1),
                   np.einsum("knj,kj->kn", centred, e2)], axis=-1)  # (K, N, 2) mm
    # algebraic: u^2 + v^2 = 2 a u + 2 b v + c
    design = np.concatenate([2 * uv, np.ones(uv.shape[:2] + (1,))], axis=-1)
    gram = np.einsum("kni,knj->kij", design, design)  # its normal equations: a start only
    abc = np.linalg.solve(gram, np.einsum("kni,kn->ki", design, (uv**2).sum(axis=2))[..., None])
    abc = abc[..., 0]
    radius = np.sqrt(np.maximum(abc[:, 2] + abc[:, 0] ** 2 + abc[:, 1] ** 2, 0.0))
    circle = np.column_stack([abc[:, :2], radius])  # (K, 3): a, b, radius
    residuals, cost = _circle_residuals(uv, circle)
    for _ in range(CIRCLE_ITERATIONS):
        offsets = uv - circle[:, None, :2]
        distance = np.maximum(np.linalg.norm(offsets, axis=2), 1e-300)
        jacobian = np.concatenate([-offsets / distance[..., None],
                                   -np.ones(distance.shape + (1,))], axis=2)
        normal_matrix = np.einsum("kni,knj->kij", jacobian, jacobian)
        gradient = np.einsum("kni,kn->ki", jacobian, residuals)
        step = -np.linalg.solve(normal_matrix, gradient[..., None])[..., 0]
        if np.all(np.abs(step).max(axis=1) <= CIRCLE_TOLERANCE * (1 + np.abs(circle[:, 2]))):
            break
        for _ in range(30):  # halve the steps that would not lower the sum of squares
            trial = circle + step
            trial_residuals, trial_cost = _circle_residuals(uv, trial)
            worse = trial_cost > cost
            if not worse.any():
                break
            step[worse] /= 2
        better = trial_cost <= cost
        circle[better], residuals[better], cost[better] = (trial[better],
                                                           trial_residuals[better],
                                                           trial_cost[better])
    centre = centroid + circle[:, :1] * e1 + circle[:, 1:2] * e2
    out_of_plane = np.einsum("knj,kj->kn", centred, normal)
    rms = np.sqrt(np.mean(residuals**2 + out_of_plane**2, axis=1))
    return [Circle3D(c, n, float(abs(r)), float(e))
            for c, n, r, e in zip(centre, normal, circle[:, 2], rms, strict=True)]


def _circle_residuals(uv: np.ndarray, circle: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each point's distance (K, N) mm to its set's circle (a, b, radius) in the plane,
    less the radius, and each set's sum of their squares (K,)."""
    residuals = np.linalg.norm(uv - circle[:, None, :2], axis=2) - circle[:, 2:]
    return residuals, (residuals**2).sum(axis=1)
