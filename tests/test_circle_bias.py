"""The analytic perspective bias of circle centres against a brute-force ellipse fit."""

import cv2
import numpy as np
import pytest

from core.geometry.circle_bias import ellipse_centre_bias_px

K = np.array([[1700.0, 0.0, 639.5], [0.0, 1700.0, 511.5], [0.0, 0.0, 1.0]])
RADIUS_MM = 3.75
# A 7 x 7 grid of 15 mm spacing, centred on the board's origin.
CENTRES_MM = np.stack(np.meshgrid(np.arange(-3, 4), np.arange(-3, 4)), -1).reshape(-1, 2) * 15.0


def tilted(tilt_deg: float, about=(1.0, 0.0, 0.0), distance_mm: float = 400.0):
    """Pose of a board tilted about an axis through its origin, on the optical axis."""
    R = cv2.Rodrigues(np.radians(tilt_deg) * np.asarray(about, float).reshape(3, 1))[0]
    return R, np.array([0.0, 0.0, distance_mm])


def rim_ellipse_centres(R: np.ndarray, t: np.ndarray, samples: int = 2000) -> np.ndarray:
    """Centres (N, 2) px of ellipses fitted to 2000 projected points of each dot's rim."""
    angles = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    ring = RADIUS_MM * np.column_stack([np.cos(angles), np.sin(angles)])
    centres = []
    for c in CENTRES_MM:
        rim = np.column_stack([c + ring, np.zeros(samples)]) @ R.T + t
        uv = rim @ K.T
        uv = (uv[:, :2] / uv[:, 2:]).astype(np.float32)
        # fitEllipse works in float32: fit about the rim's mean to keep its precision.
        mean = uv.mean(axis=0)
        (u, v), _, _ = cv2.fitEllipse(uv - mean)
        centres.append(mean + (u, v))
    return np.array(centres)


def projected_centres(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    uv = np.column_stack([CENTRES_MM, np.zeros(len(CENTRES_MM))]) @ R.T + t
    uv = uv @ K.T
    return uv[:, :2] / uv[:, 2:]


def test_face_on_board_has_no_bias():
    R = np.eye(3)
    t = np.array([-40.0, 25.0, 600.0])  # off the optical axis, but parallel to the image
    bias = ellipse_centre_bias_px(K, R, t, CENTRES_MM, RADIUS_MM)
    assert bias.shape == (len(CENTRES_MM), 2)
    assert np.abs(bias).max() < 1e-9


@pytest.mark.parametrize("tilt_deg, about", [(40.0, (1, 0, 0)), (60.0, (0.6, 0.8, 0)),
                                             (25.0, (0.3, -0.2, 0.93))])
def test_bias_matches_ellipse_fitted_to_projected_rims(tilt_deg, about):
    R, t = tilted(tilt_deg, about / np.linalg.norm(about))
    bias = ellipse_centre_bias_px(K, R, t, CENTRES_MM, RADIUS_MM)
    fitted = rim_ellipse_centres(R, t) - projected_centres(R, t)
    assert np.abs(bias).max() > 0.01  # a check that means something
    np.testing.assert_allclose(bias, fitted, rtol=0, atol=1e-3)


def test_bias_grows_with_tilt():
    """Up to 45 degrees; beyond, foreshortening shrinks the dots' images faster."""
    tilts = np.arange(0.0, 50.0, 5.0)
    largest = [np.linalg.norm(ellipse_centre_bias_px(K, *tilted(tilt), CENTRES_MM, RADIUS_MM),
                              axis=1).max()
               for tilt in tilts]
    assert largest[0] < 1e-9
    assert np.all(np.diff(largest) > 0)


@pytest.mark.parametrize("tilt_deg", [10.0, 45.0, 80.0])
def test_dot_on_the_axis_matches_closed_form(tilt_deg):
    """A dot centred on the optical axis, the board tilted by a about x, at distance d.

    Its image is symmetric about the column of the principal point, so the ellipse's
    top and bottom are the images of the rim points (0, +-r): the centre lies
    -f r^2 sin a cos a / (d^2 - r^2 sin^2 a) px down from the image of the dot's centre.
    """
    d, a = 400.0, np.radians(tilt_deg)
    R, t = tilted(tilt_deg, distance_mm=d)
    bias = ellipse_centre_bias_px(K, R, t, np.zeros((1, 2)), RADIUS_MM)[0]
    expected = -K[1, 1] * RADIUS_MM**2 * np.sin(a) * np.cos(a) / (
        d**2 - (RADIUS_MM * np.sin(a)) ** 2)
    np.testing.assert_allclose(bias, [0.0, expected], rtol=1e-9, atol=1e-12)
