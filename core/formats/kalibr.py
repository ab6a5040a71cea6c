"""The rig as a Kalibr camchain (FORMATS.md section 5, `kalibr`).

`cam0` is the main camera at pan = tilt = 0, then the auxiliary cameras in name order;
each is a pinhole camera with Kalibr's radtan distortion ([k1, k2, r1, r2], OpenCV's
k1, k2, p1, p2) and the topic `/NAME/image_raw`, from which the camera's name is read
back. `T_cn_cnm1` of cam1... maps a point in the previous camera's frame to this camera's
(4 x 4, metres). A camera whose distortion radtan cannot express (k3 or any later
coefficient of OpenCV's not zero) is refused (InputError), naming the coefficient
and the way to a file Kalibr takes: intrinsics of the radtan model (k3 held at 0).
"""

from __future__ import annotations

import os

import numpy as np

from core.calibration.cameras import DISTORTION_PARAMETERS
from core.calibration.document import Calibration
from core.calibration.placement import MAIN, cameras_in_main
from core.errors import InputError
from core.files import dump_yaml, write_atomically
from core.geometry.camera import CameraModel
from core.geometry.kinematics import Pose
from core.messages import say

RADTAN = 4  # k1, k2, p1, p2


def write_camchain(calibration: Calibration, path: str | os.PathLike,
                   where: str = "calibration") -> None:
    write_atomically(path, dump_yaml(camchain(calibration, where)))


def camchain(calibration: Calibration, where: str = "calibration") -> dict:
    """The camchain document of every camera with intrinsics, main first."""
    if MAIN not in calibration.cameras:
        raise InputError(say("a Kalibr camchain starts with the main camera, and the calibration "
                             "has no intrinsics of it"), where)
    poses = cameras_in_main(calibration, where)
    names = [name for name in poses if name in calibration.cameras]
    out, previous = {}, None
    for index, name in enumerate(names):
        entry = radtan_camera(calibration.cameras[name].model, name, where)
        if previous is not None:
            entry["T_cn_cnm1"] = homogeneous_m(poses[previous].then(poses[name].inverse()))
        out[f"cam{index}"] = entry
        previous = name
    return out


def radtan_camera(model: CameraModel, name: str, where: str) -> dict:
    """Camera `name`'s entry without its place; InputError when its distortion has a
    non-zero coefficient beyond radtan's four, naming the way to a file Kalibr takes."""
    d = np.pad(model.dist_coeffs, (0, max(0, RADTAN - model.dist_coeffs.size)))
    beyond = np.flatnonzero(d[RADTAN:])
    if beyond.size:
        k = RADTAN + int(beyond[0])
        raise InputError(say("camera {camera}: Kalibr's radtan distortion has no {coefficient} "
                             "(it is {value:.6g} here): radtan holds k1, k2, p1, p2 only; "
                             "calibrate the camera's intrinsics with --model radtan (k3 held "
                             "at 0) for a file Kalibr takes", camera=name,
                             coefficient=DISTORTION_PARAMETERS[k], value=float(d[k])), where)
    k = model.camera_matrix
    return {"camera_model": "pinhole",
            "intrinsics": [float(k[0, 0]), float(k[1, 1]), float(k[0, 2]), float(k[1, 2])],
            "distortion_model": "radtan",
            "distortion_coeffs": [float(v) for v in d[:RADTAN]],
            "resolution": [int(model.image_size[0]), int(model.image_size[1])],
            "rostopic": f"/{name}/image_raw"}


def homogeneous_m(pose: Pose) -> list[list[float]]:
    """`pose` as a 4 x 4 matrix with its translation in metres."""
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = pose.R, pose.t / 1000.0
    return out.tolist()
