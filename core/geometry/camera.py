"""The pinhole camera with OpenCV distortion: projection and exact back-projection.

Frames follow OpenCV (x right, y down, z forward), pixels have their origin at the
centre of the top-left pixel, lengths are mm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class CameraModel:
    """Intrinsics of one camera.

    camera_matrix: (3, 3) K in pixels; dist_coeffs: OpenCV order (k1, k2, p1, p2, k3
    [, k4, k5, k6 [, s1..s4]]); image_size: (width, height) in pixels.
    """

    camera_matrix: np.ndarray
    dist_coeffs: np.ndarray
    image_size: tuple[int, int]

    def __post_init__(self):
        object.__setattr__(self, "camera_matrix", np.asarray(self.camera_matrix, float))
        object.__setattr__(self, "dist_coeffs", np.asarray(self.dist_coeffs, float).ravel())

    def project(self, points_cam_mm: np.ndarray) -> np.ndarray:
        """Pixels (N, 2) of points (N, 3) given in the camera frame (mm)."""
        return self.project_with_derivative(points_cam_mm)[0]

    def project_with_derivative(self, points_cam_mm: np.ndarray
                                ) -> tuple[np.ndarray, np.ndarray]:
        """Pixels (N, 2) of points (N, 3) given in the camera frame (mm), and their
        derivative with respect to the points (N, 2, 3, px/mm): OpenCV's (it computes it
        with every projection), which the fits' analytic Jacobians chain through."""
        import cv2

        pts = np.asarray(points_cam_mm, float).reshape(-1, 1, 3)
        uv, jacobian = cv2.projectPoints(pts, np.zeros(3), np.zeros(3), self.camera_matrix,
                                         self.dist_coeffs)
        return uv.reshape(-1, 2), jacobian[:, 3:6].reshape(-1, 2, 3)  # d/d tvec = d/d point

    def distort_normalized(self, xy: np.ndarray) -> np.ndarray:
        """Distorted normalized coordinates (N, 2) of ideal normalized coordinates (N, 2)."""
        x, y = np.asarray(xy, float).T
        d = np.zeros(12)
        d[: self.dist_coeffs.size] = self.dist_coeffs
        k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4 = d
        r2 = x * x + y * y
        radial = (1 + r2 * (k1 + r2 * (k2 + r2 * k3))) / (1 + r2 * (k4 + r2 * (k5 + r2 * k6)))
        xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x) + s1 * r2 + s2 * r2 * r2
        yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y + s3 * r2 + s4 * r2 * r2
        return np.column_stack([xd, yd])

    def normalized(self, pixels: np.ndarray, iterations: int = 20,
                   start: np.ndarray | None = None) -> np.ndarray:
        """Ideal (undistorted) normalized coordinates (N, 2) of pixels (N, 2).

        OpenCV's undistortPoints stops after a few fixed-point steps, which leaves
        errors of 1e-3 px under strong distortion; this finishes with Newton steps
        on the forward model until the reprojection error is below 1e-9 px. `start`
        (N, 2), where given, are guesses to begin from instead of undistortPoints's (a
        guess already within 1e-9 px costs one evaluation of the model); undistortPoints
        stands in for those that are not finite.
        """
        import cv2

        uv = np.asarray(pixels, float).reshape(-1, 2)
        k = self.camera_matrix
        if start is None:
            xy = cv2.undistortPoints(uv.reshape(-1, 1, 2), k, self.dist_coeffs).reshape(-1, 2)
        else:
            xy = np.array(start, float).reshape(-1, 2)
            lost = ~np.isfinite(xy).all(axis=1)
            if lost.any():
                xy[lost] = cv2.undistortPoints(uv[lost].reshape(-1, 1, 2), k,
                                               self.dist_coeffs).reshape(-1, 2)
        target = np.column_stack([(uv[:, 0] - k[0, 2]) / k[0, 0],
                                  (uv[:, 1] - k[1, 2]) / k[1, 1]])
        h = 1e-7
        for _ in range(iterations):
            f = self.distort_normalized(xy) - target
            if np.max(np.abs(f)) * k[0, 0] < 1e-9:
                break
            fx = (self.distort_normalized(xy + [h, 0]) - self.distort_normalized(xy)) / h
            fy = (self.distort_normalized(xy + [0, h]) - self.distort_normalized(xy)) / h
            det = fx[:, 0] * fy[:, 1] - fy[:, 0] * fx[:, 1]
            dx = (f[:, 0] * fy[:, 1] - fy[:, 0] * f[:, 1]) / det
            dy = (fx[:, 0] * f[:, 1] - f[:, 0] * fx[:, 1]) / det
            xy = xy - np.column_stack([dx, dy])
        return xy

    def undistort_image(self, image: np.ndarray) -> np.ndarray:
        """`image` as the ideal pinhole camera with the same camera matrix would see it
        (straight lines straight), same size; what falls outside the image is black."""
        import cv2

        return cv2.undistort(image, self.camera_matrix, self.dist_coeffs)

    def resized(self, image_size: tuple[int, int]) -> CameraModel:
        """The same lens and view on a sensor of `image_size` (width, height) pixels: the
        focal lengths and principal point scaled with the image, each axis by its own
        ratio (pixel centres at integer positions: c' = (c + 0.5) s - 0.5), the
        distortion, which acts on normalized coordinates, unchanged."""
        width, height = image_size
        sx, sy = width / self.image_size[0], height / self.image_size[1]
        k = self.camera_matrix.copy()
        k[0, 0], k[0, 2] = k[0, 0] * sx, (k[0, 2] + 0.5) * sx - 0.5
        k[1, 1], k[1, 2] = k[1, 1] * sy, (k[1, 2] + 0.5) * sy - 0.5
        return CameraModel(k, self.dist_coeffs, (width, height))
