"""A camera's intrinsics in other tools' formats (FORMATS.md section 5).

- ``opencv``: the FileStorage file OpenCV's calibration sample writes
  (`camera_matrix`, `distortion_coefficients`, `image_width`, `image_height`);
  the format (YAML, XML or JSON) follows the output file's extension.
- ``ros``: the camera_info YAML of ROS camera_calibration_parsers.
"""

from __future__ import annotations

import os

import numpy as np

from core.calibration.document import Calibration
from core.errors import InputError
from core.files import dump_yaml, write_atomically, write_with

FORMATS = ("opencv", "ros")


def export_camera(calibration: Calibration, camera: str, fmt: str, path: str | os.PathLike,
                  where: str = "calibration") -> None:
    """Write camera `camera`'s intrinsics to `path` in format `fmt`."""
    found = calibration.cameras.get(camera)
    if found is None:
        raise InputError(f"holds no intrinsics of camera {camera} (it has: "
                         f"{', '.join(calibration.cameras) or 'none'})", str(where))
    model = found.model
    if fmt == "opencv":
        write_with(path, lambda tmp: _write_opencv(tmp, model))
    elif fmt == "ros":
        write_atomically(path, dump_yaml(ros_camera_info(model, camera)))
    else:
        raise InputError(f"unknown format {fmt!r} (known: {', '.join(FORMATS)})")


def _write_opencv(path: str, model) -> None:
    import cv2

    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    if not fs.isOpened():
        raise InputError("OpenCV cannot write this file (use .yaml, .yml, .xml or .json)", path)
    fs.write("image_width", int(model.image_size[0]))
    fs.write("image_height", int(model.image_size[1]))
    fs.write("camera_matrix", model.camera_matrix)
    fs.write("distortion_coefficients", model.dist_coeffs.reshape(-1, 1))
    fs.release()


def ros_camera_info(model, camera_name: str) -> dict:
    """The camera_info document of ROS for an unrectified monocular camera."""
    d = model.dist_coeffs
    if d.size <= 5:
        distortion_model, d = "plumb_bob", np.pad(d, (0, 5 - d.size))
    elif d.size == 8:
        distortion_model = "rational_polynomial"
    else:
        raise InputError(f"ROS camera_info has no model with {d.size} distortion coefficients "
                         "(thin-prism or tilt terms)", camera_name)
    k = model.camera_matrix
    projection = np.hstack([k, np.zeros((3, 1))])
    return {
        "image_width": int(model.image_size[0]),
        "image_height": int(model.image_size[1]),
        "camera_name": camera_name,
        "camera_matrix": {"rows": 3, "cols": 3, "data": k.ravel()},
        "distortion_model": distortion_model,
        "distortion_coefficients": {"rows": 1, "cols": int(d.size), "data": d},
        "rectification_matrix": {"rows": 3, "cols": 3, "data": np.eye(3).ravel()},
        "projection_matrix": {"rows": 3, "cols": 4, "data": projection.ravel()},
    }
