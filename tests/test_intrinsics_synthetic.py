"""Intrinsics recovered from observations with exactly known truth."""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from core.detection.images import Detection
from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel
from core.geometry.targets import Target
from core.procedures.intrinsics import IntrinsicsOptions, calibrate_intrinsics

TRUTH = CameraModel(np.array([[1700.0, 0, 630.0], [0, 1702.0, 500.0], [0, 0, 1]]),
                    np.array([-0.2, 0.15, 0.001, -0.0008, -0.05]), (1280, 1024))
BOARD = Target("chessboard", (11, 8), 15.0)


def observations(rng, views=12, noise_px=0.1, camera=TRUTH):
    """Detections of the board in random poses that keep it in the image."""
    found = []
    centre = BOARD.object_points().mean(axis=0)
    while len(found) < views:
        rotation, _ = cv2.Rodrigues(rng.normal(0, 0.35, 3) + [np.pi, 0, 0])
        distance = rng.uniform(450, 800)
        offset = rng.uniform(-0.25, 0.25, 2) * distance
        t = np.array([offset[0], offset[1], distance]) - rotation @ centre
        cam = BOARD.object_points() @ rotation.T + t
        uv = camera.project(cam)
        w, h = camera.image_size
        if (uv.min() < 5 or uv[:, 0].max() > w - 5 or uv[:, 1].max() > h - 5
                or (rotation[:, 2] @ t) > 0):  # outside, or seen from behind
            continue
        uv = uv + rng.normal(0, noise_px, uv.shape)
        found.append((Detection(f"view{len(found)}", True, "", camera.image_size, uv,
                                np.arange(BOARD.point_count)), BOARD))
    return found


def test_known_intrinsics_are_recovered():
    rng = np.random.default_rng(7)
    result = calibrate_intrinsics(observations(rng))
    k, std = result.camera.camera_matrix, result.camera_matrix_std_px
    for name, (i, j) in {"fx": (0, 0), "fy": (1, 1), "cx": (0, 2), "cy": (1, 2)}.items():
        error = k[i, j] - TRUTH.camera_matrix[i, j]
        assert abs(error) < 4 * std[name], (name, error, std[name])
    assert abs(k[0, 0] / 1700 - 1) < 1e-3
    np.testing.assert_allclose(result.camera.dist_coeffs[:2], TRUTH.dist_coeffs[:2], atol=0.02)
    assert 0.12 < result.rms_px < 0.15  # per point: 0.1 px per coordinate, times sqrt(2)
    assert result.views_used == 12 and not result.rejected_views


def test_reported_uncertainty_is_honest():
    """Over 40 runs of the same ten poses, each with fresh noise, the spread of fx, fy,
    cx and cy is their reported standard deviation: 0.8 to 1.25 (the spread of 40 is
    good to about 11 %; poses drawn anew per run had left only the order of magnitude)."""
    exact = observations(np.random.default_rng(11), views=10, noise_px=0.0)
    rng = np.random.default_rng(12)
    found, reported = [], []
    for _ in range(40):
        noisy = [(replace(d, points_px=d.points_px + rng.normal(0, 0.3, d.points_px.shape)), t)
                 for d, t in exact]
        result = calibrate_intrinsics(noisy)
        k = result.camera.camera_matrix
        found.append([k[0, 0], k[1, 1], k[0, 2], k[1, 2]])
        reported.append([result.camera_matrix_std_px[n] for n in ("fx", "fy", "cx", "cy")])
    ratio = np.std(found, axis=0, ddof=1) / np.sqrt(np.mean(np.square(reported), axis=0))
    assert np.all((ratio > 0.8) & (ratio < 1.25)), ratio


def test_outliers_are_rejected_worst_first():
    rng = np.random.default_rng(3)
    views = observations(rng, views=10)
    bad, target = views[4]
    spoiled = Detection(bad.image, True, "", bad.image_size,
                        bad.points_px + rng.normal(0, 3.0, bad.points_px.shape), bad.ids)
    views[4] = (spoiled, target)
    result = calibrate_intrinsics(views)
    assert list(result.rejected_views) == ["view4"]
    assert result.rejected_views["view4"] > 2.0
    kept = calibrate_intrinsics(views, IntrinsicsOptions(reject_outliers=False))
    assert "view4" in kept.per_view_rms_px and kept.rms_px > result.rms_px


def test_rational_model_and_fixed_parameters():
    rng = np.random.default_rng(5)
    views = observations(rng, views=14)
    rational = calibrate_intrinsics(views, IntrinsicsOptions(model="rational"))
    assert rational.camera.dist_coeffs.size == 8
    fixed = calibrate_intrinsics(views, IntrinsicsOptions(fix_principal_point=True,
                                                          fix_aspect_ratio=True))
    k = fixed.camera.camera_matrix
    assert k[0, 0] == pytest.approx(k[1, 1])
    assert (k[0, 2], k[1, 2]) == pytest.approx((639.5, 511.5))


def test_coverage_map():
    rng = np.random.default_rng(9)
    result = calibrate_intrinsics(observations(rng))
    assert result.coverage.counts.sum() == 12 * BOARD.point_count
    assert 0 < result.coverage.covered_fraction <= 1
    assert len(result.coverage.text()) == result.coverage.grid[1]


def test_too_few_views():
    rng = np.random.default_rng(1)
    with pytest.raises(DegenerateGeometry, match="2 usable view"):
        calibrate_intrinsics(observations(rng, views=2))
    with pytest.raises(DegenerateGeometry, match="found in none"):
        calibrate_intrinsics([(Detection("x", False, "no board"), BOARD)])
