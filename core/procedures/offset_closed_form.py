"""Seed 000's closed form for the optical-centre-to-axis distance l, corrected (MATH.md 4).

Its model (seed 000 fig. 2, eq. 3): the pan axis is parallel to the camera's y axis
and crosses the optical axis at distance l behind the optical centre. For a feature
with normalized coordinates (X1, Y1) before and X2 after a turn θ:

    z / l = (X2 (cos θ - 1) + sin θ) / (cos θ (X1 - X2) - sin θ (X1 X2 + 1))
    P / l = (X1 z/l, Y1 z/l, z/l)

and two features a known distance D apart give l = D / |P_a/l - P_b/l|. Seed 000's
eq. 11 prints a Y term where the difference of the z/l values belongs; this is the
corrected form, which reproduces its Tables 2 and 3.

The form is exact only in its model's geometry: an offset with a sideways component
biases it, and it cannot tell an axis in front of the camera from one behind.
`closed_form_on_frames` also reports how far the model's prediction of the second
view misses the measured one, which says when its assumption does not hold.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel

ASSUMPTION_FACTOR = 3.0  # model misses the second view by more than this times the noise
MOST_PAIRS = 2000  # corner pairs used from two frames (the farthest apart first)


def depth_over_l(x_before: np.ndarray, x_after: np.ndarray, theta_rad: float) -> np.ndarray:
    """z / l of features from their normalized x before (X1) and after (X2) the turn."""
    c, s = np.cos(theta_rad), np.sin(theta_rad)
    denominator = c * (x_before - x_after) - s * (x_before * x_after + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return (x_after * (c - 1) + s) / denominator


def points_over_l(before_xy: np.ndarray, after_x: np.ndarray, theta_rad: float) -> np.ndarray:
    """P / l (N, 3) in the camera frame before the turn, from normalized coordinates."""
    z = depth_over_l(before_xy[:, 0], after_x, theta_rad)
    return np.column_stack([before_xy[:, 0] * z, before_xy[:, 1] * z, z])


def distance_from_pairs(before_a: np.ndarray, before_b: np.ndarray, after_a: np.ndarray,
                        after_b: np.ndarray, distance_mm: np.ndarray, theta_deg: float
                        ) -> np.ndarray:
    """l (mm) per feature pair: normalized (N, 2) coordinates before and after, D (N,)."""
    theta = np.radians(theta_deg)
    pa = points_over_l(before_a, after_a[:, 0], theta)
    pb = points_over_l(before_b, after_b[:, 0], theta)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray(distance_mm, float) / np.linalg.norm(pa - pb, axis=1)


@dataclass(frozen=True, eq=False)
class ClosedFormResult:
    """l per corner pair of two frames (mm), their mean and spread, and the check."""

    per_pair_mm: np.ndarray
    mean_mm: float  # as seed 000 reports it; noise biases it low (|ΔP| grows with noise)
    median_mm: float
    spread_mm: float  # the per-pair values' standard deviation (not the mean's uncertainty)
    theta_deg: float
    model_residual_px: float  # RMS miss of the model's predicted second view
    assumption_holds: bool


def closed_form_on_frames(camera: CameraModel, object_points: np.ndarray, ids_before,
                          points_before, ids_after, points_after, turn_deg: float,
                          noise_px: float = 0.3) -> ClosedFormResult:
    """The closed form on the pairs of board corners seen in both frames.

    object_points (M, 3) mm: the board's points (their distances are known); ids and
    pixel points (N, 2) of each frame, undistorted here with the camera's model;
    turn_deg: the change of the reading. The form's θ turns about the camera's +y
    (down); a pan axis pointing up turns the other way, so the sign that puts the
    points in front of the camera is taken. Its assumption is said not to hold when
    its model misses the second view by more than ASSUMPTION_FACTOR times `noise_px`
    (the corners' noise, px).
    """
    common, ia, ib = np.intersect1d(ids_before, ids_after, return_indices=True)
    if len(common) < 2:
        raise DegenerateGeometry("the two frames share fewer than 2 board points")
    if abs(turn_deg) < 1e-6:
        raise DegenerateGeometry("the two frames are at one angle: the closed form needs a turn")
    before = camera.normalized(np.asarray(points_before)[ia])
    after = camera.normalized(np.asarray(points_after)[ib])
    in_front = np.median(depth_over_l(before[:, 0], after[:, 0], np.radians(turn_deg))) > 0
    theta_deg = turn_deg if in_front else -turn_deg
    board = object_points[common]
    pairs = np.array(list(itertools.combinations(range(len(common)), 2)))
    span = np.linalg.norm(board[pairs[:, 0]] - board[pairs[:, 1]], axis=1)
    pairs, span = pairs[np.argsort(-span)][:MOST_PAIRS], np.sort(span)[::-1][:MOST_PAIRS]
    per_pair = distance_from_pairs(before[pairs[:, 0]], before[pairs[:, 1]],
                                   after[pairs[:, 0]], after[pairs[:, 1]], span, theta_deg)
    per_pair = per_pair[np.isfinite(per_pair)]
    if per_pair.size == 0:
        raise DegenerateGeometry("the closed form is undefined for these frames")
    l_mm = float(np.median(per_pair))
    residual = _model_residual(camera, before, after, l_mm, np.radians(theta_deg))
    return ClosedFormResult(per_pair, float(per_pair.mean()), float(np.median(per_pair)),
                            float(per_pair.std(ddof=1))
                            if per_pair.size > 1 else 0.0, theta_deg, residual,
                            residual <= ASSUMPTION_FACTOR * max(noise_px, 0.05))


def _model_residual(camera: CameraModel, before: np.ndarray, after: np.ndarray, l_mm: float,
                    theta: float) -> float:
    """RMS px by which the model (axis ∥ y through (0, 0, -l)) misses the second view."""
    p = points_over_l(before, after[:, 0], theta) * l_mm
    c, s = np.cos(theta), np.sin(theta)
    centred = p + [0.0, 0.0, l_mm]  # about the model's axis point
    # the scene turns by -θ about y in the turned camera's frame (seed 000 eq. 5)
    x = c * centred[:, 0] - s * centred[:, 2]
    z = s * centred[:, 0] + c * centred[:, 2] - l_mm
    predicted = np.column_stack([x / z, p[:, 1] / z])
    focal = camera.camera_matrix[[0, 1], [0, 1]]
    return float(np.sqrt(np.mean(np.sum(((predicted - after) * focal) ** 2, axis=1))))
