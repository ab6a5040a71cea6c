"""The perspective bias of circle centres: where a dot's image centre is not its centre's image.

A pinhole camera maps the board plane to the image by a homography H. A circle on
the board is a conic, so its image is a conic too (an ellipse when the whole circle
is in front of the camera), but a homography does not map the centre of a conic to
the centre of its image: only an affine map does. A detector that measures the
centre of the dot's image (a centroid, an ellipse fit) therefore finds the ellipse's
centre, which lies off the projection of the dot's true centre, towards the part of
the dot nearer the camera (which is imaged larger). The offset is zero when the board
faces the camera squarely (then H is affine). It is about f r^2 sin a cos a / d^2 px
for a dot of radius r on the optical axis at distance d, the board tilted by a, with
a focal length of f px: it grows with the dot's size, as the board comes closer, and
with the tilt up to about 45 degrees, beyond which foreshortening shrinks the dot's
image faster.

The computation is exact: with C the circle's conic in board coordinates, the dual
conic of the image is H C^-1 H^T, and the centre of a conic is the pole of the line
at infinity, i.e. (H C^-1 H^T) (0, 0, 1)^T in homogeneous pixels.

Frames and units: board frame of `core.geometry.targets` (mm), poses board to camera,
x_cam = R @ x_board + t (mm), pixels with the origin at the centre of the top-left
pixel (OpenCV). Lens distortion is not modelled: this is the pinhole part only.
"""

from __future__ import annotations

import numpy as np


def ellipse_centre_bias_px(
    camera_matrix: np.ndarray,
    R_board_in_camera: np.ndarray,
    t_board_in_camera_mm: np.ndarray,
    centres_board_mm: np.ndarray,
    radius_mm: float,
) -> np.ndarray:
    """Centre of each dot's image minus the image of its centre (N, 2), px.

    camera_matrix: pinhole K (3, 3); (R_board_in_camera, t_board_in_camera_mm): board to camera;
    centres_board_mm: dot centres (N, 2) in the board plane (z = 0); radius_mm: the
    dots' radius. Every dot must lie wholly in front of the camera.
    """
    K = np.asarray(camera_matrix, float).reshape(3, 3)
    R = np.asarray(R_board_in_camera, float).reshape(3, 3)
    t = np.asarray(t_board_in_camera_mm, float).reshape(3)
    H = K @ np.column_stack([R[:, 0], R[:, 1], t])  # board (x, y, 1) to pixels
    centres = np.asarray(centres_board_mm, float).reshape(-1, 2)
    homogeneous = np.column_stack([centres, np.ones(len(centres))])
    # The circle |x - c| = r has conic C = [[I, -c], [-c^T, |c|^2 - r^2]] and dual conic
    # C^-1 proportional to [[r^2 I - c c^T, -c], [-c^T, -1]]. Its last column, the pole
    # of the line at infinity, is -(c, 1): the circle's centre. The image's centre is
    # H C^-1 H^T (0, 0, 1)^T = H C^-1 h3, with h3 = H[2] the third row of H.
    h3 = H[2]
    dual = np.empty((len(centres), 3, 3))
    dual[:, :2, :2] = radius_mm**2 * np.eye(2) - centres[:, :, None] * centres[:, None, :]
    dual[:, :2, 2] = dual[:, 2, :2] = -centres
    dual[:, 2, 2] = -1.0
    pole = (dual @ h3) @ H.T  # (N, 3): H (C^-1 h3) for each dot
    image_of_centre = homogeneous @ H.T
    return pole[:, :2] / pole[:, 2:] - image_of_centre[:, :2] / image_of_centre[:, 2:]
