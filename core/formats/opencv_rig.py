"""Every camera of the rig in one OpenCV FileStorage (FORMATS.md section 5, `opencv-rig`).

Per camera NAME with intrinsics: `NAME_camera_matrix` (3 x 3, px),
`NAME_distortion_coefficients` (n x 1, OpenCV's order), `NAME_image_size` ([w, h], as
OpenCV writes a cv::Size), and `NAME_R` (3 x 3), `NAME_T` (3 x 1, mm) mapping a point in
the reference camera's frame into NAME's, x_NAME = R x_reference + T, as
cv2.stereoCalibrate returns R and T for the pair (reference, NAME); `reference` names the
reference camera: the rig's (`rig_reference`, aux1) when the calibration has a rig,
else main (the main camera at pan = tilt = 0). The format (YAML, XML or JSON) follows
the file's extension.
"""

from __future__ import annotations

import os
from pathlib import Path

from core.calibration.document import Calibration
from core.calibration.placement import MAIN, cameras_in_main
from core.errors import InputError
from core.files import write_with
from core.messages import say

FILESTORAGE_SUFFIXES = (".yaml", ".yml", ".xml", ".json")  # OpenCV's, maybe then .gz


def check_filestorage_name(path: str | os.PathLike) -> None:
    """InputError unless `path`'s extension is one OpenCV's FileStorage writes by: given
    another (rig.urdf), it writes YAML under that name without a word."""
    suffixes = [s.lower() for s in Path(path).suffixes]
    if suffixes[-1:] == [".gz"]:
        suffixes.pop()
    if not suffixes or suffixes[-1] not in FILESTORAGE_SUFFIXES:
        raise InputError(say("OpenCV cannot write this file (use .yaml, .yml, .xml or .json)"),
                         str(path))


def write_opencv_rig(calibration: Calibration, path: str | os.PathLike,
                     where: str = "calibration") -> None:
    check_filestorage_name(path)
    reference = rig_reference(calibration)
    poses = cameras_in_main(calibration, where)
    names = [name for name in poses if name in calibration.cameras]
    if not names:
        raise InputError(say("the calibration holds no camera intrinsics"), where)

    def write(tmp: str) -> None:
        import cv2

        fs = cv2.FileStorage(tmp, cv2.FILE_STORAGE_WRITE)
        if not fs.isOpened():
            raise InputError(say("OpenCV cannot write this file (use .yaml, .yml, .xml or .json)"),
                             str(path))
        fs.write("reference", reference)
        for name in names:
            model = calibration.cameras[name].model
            to_camera = poses[reference].then(poses[name].inverse())
            fs.write(f"{name}_camera_matrix", model.camera_matrix)
            fs.write(f"{name}_distortion_coefficients", model.dist_coeffs.reshape(-1, 1))
            fs.startWriteStruct(f"{name}_image_size", cv2.FileNode_SEQ | cv2.FileNode_FLOW)
            for size in model.image_size:
                fs.write("", int(size))
            fs.endWriteStruct()
            fs.write(f"{name}_R", to_camera.R)
            fs.write(f"{name}_T", to_camera.t.reshape(3, 1))
        fs.release()

    write_with(path, write)


def rig_reference(calibration: Calibration) -> str:
    """The camera the rig's poses are written in: the rig's reference, else main."""
    placing = calibration.rig or calibration.registration
    return MAIN if placing is None else placing.reference
