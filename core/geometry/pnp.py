"""A planar target's pose in a camera, by PnP.

IPPE (the planar solution, which never falls into the mirror pose a generic PnP
start can) then Levenberg-Marquardt on the reprojection error; distortion included.
Frames: the board in the camera, x_camera = R @ x_board + t (mm).
"""

from __future__ import annotations

import numpy as np

from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel
from core.geometry.kinematics import Pose
from core.geometry.targets import Target


def board_pose(camera: CameraModel, target: Target, ids: np.ndarray, points_px: np.ndarray
               ) -> Pose:
    """The board in the camera by PnP: IPPE for the planar board, then
    Levenberg-Marquardt."""
    import cv2

    objects = target.object_points()[ids].astype(np.float64)
    image = np.asarray(points_px, np.float64).reshape(-1, 1, 2)
    ok, rvec, tvec = cv2.solvePnP(objects, image, camera.camera_matrix, camera.dist_coeffs,
                                  flags=cv2.SOLVEPNP_IPPE)
    if not ok:
        raise DegenerateGeometry("PnP failed: the board's points are degenerate")
    rvec, tvec = cv2.solvePnPRefineLM(objects, image, camera.camera_matrix,
                                      camera.dist_coeffs, rvec, tvec)
    return Pose(cv2.Rodrigues(rvec)[0], tvec.ravel())
