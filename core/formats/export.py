"""The calibration in other tools' formats (FORMATS.md section 5): `export` writes any of
them, as `rotvis export` and the application's export dialog do.

A camera's intrinsics (`CAMERA_FORMATS`, here):

- ``opencv``: the FileStorage file OpenCV's calibration sample writes
  (`camera_matrix`, `distortion_coefficients`, `image_width`, `image_height`);
  the format (YAML, XML or JSON) follows the output file's extension.
- ``ros``: the camera_info YAML of ROS camera_calibration_parsers; for every camera
  (`ALL_CAMERAS`) a folder of them, NAME.yaml.

The whole rig (`RIG_FORMATS`, each in its module): ``urdf`` (`core.formats.urdf`), ``tf``
(ROS 2 static transforms, `core.formats.ros_tf`), ``kalibr`` (a camchain,
`core.formats.kalibr`), ``opencv-rig`` (one FileStorage, `core.formats.opencv_rig`).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np

from core.calibration.document import Calibration
from core.errors import InputError
from core.files import dump_yaml, write_atomically, write_with
from core.formats.kalibr import write_camchain
from core.formats.opencv_rig import check_filestorage_name, write_opencv_rig
from core.formats.ros_tf import write_tf_launch
from core.formats.urdf import write_urdf
from core.messages import say

CAMERA_FORMATS = ("opencv", "ros")
RIG_FORMATS = ("urdf", "tf", "kalibr", "opencv-rig")
FORMATS = CAMERA_FORMATS + RIG_FORMATS
ALL_CAMERAS = "all"  # the camera "name" that writes every camera (ros: into a folder)
FOLDER_FORMATS = ("ros",)  # the formats that write a folder for ALL_CAMERAS


def export(calibration: Calibration, fmt: str, path: str | os.PathLike,
           camera: str | None = None, where: str = "calibration") -> list[Path]:
    """Write `calibration` to `path` in format `fmt` (a camera format: camera `camera`'s
    intrinsics, or with ALL_CAMERAS every camera's into the folder `path`, made if need
    be); the files written."""
    if fmt in RIG_FORMATS:
        if camera is not None:
            raise InputError(say("the {format} format holds the whole rig: it takes no camera "
                                 "(--camera is for {formats})", format=fmt,
                                 formats=" and ".join(CAMERA_FORMATS)))
        _RIG_WRITERS[fmt](calibration, path, where)
        return [Path(path)]
    if fmt not in CAMERA_FORMATS:
        raise InputError(say("unknown format {format!r} (known: {formats})", format=fmt,
                             formats=", ".join(FORMATS)))
    if camera is None:
        raise InputError(say("the {format} format holds one camera: name it (or {all!r} for "
                             "{formats})", format=fmt, all=ALL_CAMERAS,
                             formats=" and ".join(FOLDER_FORMATS)))
    if camera != ALL_CAMERAS:
        export_camera(calibration, camera, fmt, path, where)
        return [Path(path)]
    if fmt not in FOLDER_FORMATS:
        raise InputError(say("the {format} format holds one camera: {all!r} is for {formats}",
                             format=fmt, all=ALL_CAMERAS,
                             formats=" and ".join(FOLDER_FORMATS)))
    return write_camera_infos(calibration, path, where)


def exported_sections(calibration: Calibration, fmt: str, camera: str | None) -> list:
    """The sections of `calibration` that `export(calibration, fmt, ..., camera)` reads:
    the camera's intrinsics (every camera's for ALL_CAMERAS, and for the formats that
    carry intrinsics with the rig), the rig and the registration that place the cameras,
    and the turntable's axes for the URDF."""
    if fmt in CAMERA_FORMATS:
        names = list(calibration.cameras) if camera == ALL_CAMERAS else [camera]
        return [calibration.cameras[n] for n in names if n in calibration.cameras]
    sections = [calibration.rig, calibration.registration]
    if fmt == "urdf":
        sections.append(calibration.turntable)
    if fmt in ("kalibr", "opencv-rig"):
        sections += list(calibration.cameras.values())
    return [s for s in sections if s is not None]


def write_camera_infos(calibration: Calibration, folder: str | os.PathLike,
                       where: str = "calibration") -> list[Path]:
    """Every camera's ROS camera_info into `folder` (made if its parent exists), NAME.yaml
    a camera; none is written unless every one can be."""
    if not calibration.cameras:
        raise InputError(say("holds no camera intrinsics"), str(where))
    documents = {name: ros_camera_info(c.model, name) for name, c in calibration.cameras.items()}
    folder = Path(folder)
    if not folder.parent.is_dir():
        raise InputError(say("the folder to write into does not exist"), str(folder.parent))
    if folder.exists() and not folder.is_dir():
        raise InputError(say("is a file, not a folder to write the camera_info files into"),
                         str(folder))
    made = not folder.exists()
    folder.mkdir(exist_ok=True)
    written = []
    try:
        for name, document in documents.items():
            written.append(folder / f"{name}.yaml")
            write_atomically(written[-1], dump_yaml(document))
    except BaseException:  # a full disk: a folder made for them is not left half full
        if made:
            shutil.rmtree(folder, ignore_errors=True)
        raise
    return written


def export_camera(calibration: Calibration, camera: str, fmt: str, path: str | os.PathLike,
                  where: str = "calibration") -> None:
    """Write camera `camera`'s intrinsics to `path` in the camera format `fmt`."""
    found = calibration.cameras.get(camera)
    if found is None:
        raise InputError(say("holds no intrinsics of camera {camera} (it has: {cameras})",
                             camera=camera, cameras=", ".join(calibration.cameras)
                             or say("none")), str(where))
    model = found.model
    if fmt == "opencv":
        check_filestorage_name(path)
        write_with(path, lambda tmp: _write_opencv(tmp, model))
    elif fmt == "ros":
        write_atomically(path, dump_yaml(ros_camera_info(model, camera)))
    else:
        raise InputError(say("{format!r} is not a camera format (those are: {formats})",
                             format=fmt, formats=", ".join(CAMERA_FORMATS)))


def _write_opencv(path: str, model) -> None:
    import cv2

    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    if not fs.isOpened():
        raise InputError(say("OpenCV cannot write this file (use .yaml, .yml, .xml or .json)"),
                         path)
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
        raise InputError(say("ROS camera_info has no model with {count} distortion coefficients "
                             "(thin-prism or tilt terms)", count=d.size), camera_name)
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


_RIG_WRITERS = {"urdf": write_urdf, "tf": write_tf_launch, "kalibr": write_camchain,
                "opencv-rig": write_opencv_rig}
