"""Calibrations made by other tools, read into rotvis's model (FORMATS.md section 5, the
other way round from `core.formats.export`).

- ``opencv``: a FileStorage file (YAML, XML or JSON) of one camera, as OpenCV's
  calibration sample writes it: `camera_matrix`, `distortion_coefficients` (1 x N or
  N x 1), `image_width`, `image_height` (also capitalized: `Camera_Matrix`, ...). It
  names no camera.
- ``opencv-rig``: one FileStorage with, per camera NAME, `NAME_camera_matrix`,
  `NAME_distortion_coefficients`, `NAME_image_size` (width, height) and `NAME_R`,
  `NAME_T` (x_NAME = R x_reference + T, mm, as `cv2.stereoCalibrate` returns them),
  plus `reference`, the camera the others are placed from.
- ``ros``: the camera_info YAML of ROS camera_calibration_parsers (`camera_name`,
  `image_width`, `image_height`, `camera_matrix`, `distortion_model` plumb_bob or
  rational_polynomial, `distortion_coefficients`).
- ``kalibr``: a Kalibr camchain YAML: `cam0`, `cam1`, ... (pinhole, radtan), each
  named after the first segment of its `rostopic` (`/aux1/image_raw` is aux1; `camN`
  when there is none) and placed by `T_cn_cnm1` (x_n = T x_(n-1), metres).

Which one a file is comes from its content, not its name (`recognise`). The result is a
`Calibration`: each camera's intrinsics, and for the files that place the cameras the
rig (the auxiliary cameras in the reference camera, aux1 when the file has it) and the
main camera's registration in it (the file's poses are those at pan = tilt = 0). Every
section says in its provenance that it was imported, from which file and format, and
is not simulated; none carries an uncertainty, since these files give none.
"""

from __future__ import annotations

import hashlib
import os
import re
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import yaml

from core.calibration.cameras import CameraIntrinsics, read_camera_model
from core.calibration.document import Calibration
from core.calibration.fields import Fields
from core.calibration.provenance import SOFTWARE, ImportedFrom, Provenance, utc_text
from core.calibration.rig import DEFAULT_REFERENCE, Registration, RigSection
from core.errors import InputError, SchemaError
from core.files import SAFE_LOADER, read_bytes, yaml_error
from core.geometry.camera import CameraModel
from core.geometry.estimates import CameraPose
from core.geometry.kinematics import Pose
from core.messages import say

FORMATS = ("opencv", "opencv-rig", "ros", "kalibr")
FORMAT_NAMES = {"opencv": "an OpenCV FileStorage", "opencv-rig": "an OpenCV rig FileStorage",
                "ros": "a ROS camera_info", "kalibr": "a Kalibr camchain"}
MAIN = "main"  # the camera on the turntable
ROS_MODELS = {"plumb_bob": 5, "rational_polynomial": 8}  # distortion model: coefficients
MM_PER_M = 1000.0


ROTVIS = "rotvis"  # rotvis's own calibration file, read by `load_calibration`


def recognise(path: str | os.PathLike) -> str | None:
    """Which of `FORMATS` the file at `path` is, from its content: ROTVIS for a rotvis
    calibration file (any YAML mapping with `rotvis_calibration`), None for a file of
    none of them."""
    return _parsed(read_bytes(Path(path)), str(path))[0]


def import_calibration(path: str | os.PathLike, unnamed: str | None = None) -> Calibration:
    """The calibration in another tool's file at `path`; a camera the file does not name
    (an OpenCV single-camera file) is called `unnamed`. SchemaError (one line, naming
    the file) for a file of none of `FORMATS`, a camera model rotvis does not have, or
    a value that is not what it should be; InputError for an unnamed camera when
    `unnamed` is None."""
    path = Path(path)
    data = read_bytes(path)
    where = str(path)
    fmt, content = _parsed(data, where)
    if fmt in (None, ROTVIS):
        raise SchemaError(say("not a calibration that rotvis reads (rotvis's calibration.yaml, "
                              "an OpenCV FileStorage, a ROS camera_info or a Kalibr "
                              "camchain)"), where)
    if fmt == "opencv":
        model = _opencv_camera(content, where)
        if unnamed is None:
            raise InputError(say("an OpenCV file names no camera: give it as the intrinsics of one "
                                 "of the image set's cameras (cameras: NAME: intrinsics:)"),
                             where)
        cameras, poses = {unnamed: model}, {}
    elif fmt == "opencv-rig":
        cameras, poses = _opencv_rig(content, where)
    elif fmt == "ros":
        name, model = _ros_camera(content, where)
        if name is None and unnamed is None:
            raise InputError(say("the camera_info has no camera_name: give it as the intrinsics of "
                                 "one of the image set's cameras (cameras: NAME: "
                                 "intrinsics:)"), where)
        cameras, poses = {name or unnamed: model}, {}
    else:
        cameras, poses = _kalibr(content, where)
    source = ImportedFrom(path.resolve(), fmt, hashlib.sha256(data).hexdigest())
    created = utc_text(datetime.fromtimestamp(path.stat().st_mtime, UTC))

    def stamp(address: str) -> dict:
        """The provenance of the section at `address`: its identity a digest of the file
        and the address, the same every time the file is read, so that giving it again
        replaces nothing and makes nothing stale."""
        identity = hashlib.sha256(f"{source.sha256}\n{address}".encode()).hexdigest()[:12]
        return {"provenance": Provenance(identity, f"imported from {FORMAT_NAMES[fmt]}",
                                         created, False, SOFTWARE, imported_from=source)}

    sections: list = [CameraIntrinsics(name=name, model=model, **stamp(f"cameras.{name}"))
                      for name, model in cameras.items()]
    sections += _placed(poses, stamp)
    return Calibration().with_results(sections)


def _placed(poses: dict[str, Pose], stamp) -> list:
    """The rig and the registration of cameras placed in one frame (`poses`: each
    camera in that frame): the auxiliary cameras in the reference (aux1 when placed,
    else the first auxiliary camera by name) and the main camera in it."""
    auxiliary = sorted(name for name in poses if name != MAIN)
    if not auxiliary:
        return []
    reference = DEFAULT_REFERENCE if DEFAULT_REFERENCE in auxiliary else auxiliary[0]
    into_reference = poses[reference].inverse()

    def placed(name: str) -> CameraPose:
        return CameraPose(poses[name].then(into_reference), None)

    out: list = []
    others = [name for name in auxiliary if name != reference]
    if others:
        out.append(RigSection(reference=reference, cameras={n: placed(n) for n in others},
                              **stamp("rig")))
    if MAIN in poses:
        out.append(Registration(reference=reference, main=placed(MAIN),
                                **stamp("registration")))
    return out


# --- recognising --------------------------------------------------------------------------

def _parsed(data: bytes, where: str) -> tuple[str | None, object]:
    """(the format, the content to read it from): a YAML mapping for ros and kalibr, an
    open `cv2.FileStorage` for opencv and opencv-rig; (ROTVIS, None) for rotvis's own
    file, (None, None) for another. A text that is no FileStorage and no valid YAML is
    SchemaError naming the line YAML stopped at (a broken calibration.yaml, say)."""
    broken = None
    try:
        document = yaml.load(data.decode("utf-8-sig"), Loader=SAFE_LOADER)
    except yaml.YAMLError as exc:
        document, broken = None, yaml_error(exc, where)
    except UnicodeDecodeError:
        document = None
    if isinstance(document, dict):
        if "rotvis_calibration" in document:
            return ROTVIS, None
        if isinstance(document.get("cam0"), dict) and "intrinsics" in document["cam0"]:
            return "kalibr", document
        matrix = document.get("camera_matrix")
        if isinstance(matrix, dict) and "data" in matrix and "type_id" not in matrix:
            return "ros", document
    storage = _file_storage(data, where)
    if storage is None and broken is not None:
        raise broken
    if storage is None:
        return None, None
    keys = {key.lower() for key in _top_keys(storage)}
    if "reference" in keys and any(key.endswith("_camera_matrix") for key in keys):
        return "opencv-rig", storage
    if "camera_matrix" in keys:
        return "opencv", storage
    return None, None


def _file_storage(data: bytes, where: str):
    """OpenCV's reading of `data` (FileStorage YAML, XML or JSON), or None for a file
    that is none of these; SchemaError for one that begins as one but does not parse."""
    import cv2

    text = data.decode("utf-8-sig", errors="replace")
    if not text.lstrip().startswith(("%YAML", "<?xml", "<opencv_storage", "{")):
        return None  # FileStorage reads nothing else
    try:
        storage = cv2.FileStorage(text, cv2.FILE_STORAGE_READ | cv2.FILE_STORAGE_MEMORY)
    except (cv2.error, SystemError) as exc:  # SystemError: cv2.error raised in a constructor
        said = str(exc.__cause__ or exc).strip().rsplit("in function", 1)[-1].strip(" '")
        line = re.fullmatch(r"\((\d+)\): (.*)", said, re.DOTALL)  # OpenCV's "(3): what"
        raise SchemaError(say("OpenCV cannot read it as a FileStorage ({reason})",
                              reason=said if line is None else line[2]),
                          f"{where}:{line[1]}" if line else where) from None
    return storage if storage.isOpened() else None


def _top_keys(storage) -> list[str]:
    """The names of a FileStorage's top-level nodes (a FileNode's `keys()`, a method)."""
    return list(storage.root().keys())


# --- OpenCV -------------------------------------------------------------------------------

class _Storage:
    """The top-level nodes of a FileStorage by name, whatever their capitals."""

    def __init__(self, storage, where: str):
        self.where = where
        self.nodes = {key.lower(): storage.getNode(key) for key in _top_keys(storage)}

    def has(self, key: str) -> bool:
        return key.lower() in self.nodes

    def node(self, key: str):
        node = self.nodes.get(key.lower())
        if node is None:
            raise SchemaError(say("has no '{key}'", key=key), self.where)
        return node

    def array(self, key: str) -> np.ndarray:
        """A matrix, a sequence of numbers or a number, as floats."""
        node = self.node(key)
        if node.isSeq():
            values = [node.at(i).real() for i in range(node.size())]
        elif node.isMap():
            values = node.mat()
        elif node.isReal() or node.isInt():
            values = node.real()
        else:
            values = None
        if values is None:
            raise SchemaError(say("'{key}' must be a matrix or numbers", key=key),
                              self.where)
        return np.asarray(values, float)

    def text(self, key: str) -> str:
        node = self.node(key)
        if not node.isString():
            raise SchemaError(say("'{key}' must be a text", key=key), self.where)
        return node.string()

    def number(self, key: str) -> float:
        value = self.array(key)
        if value.size != 1:
            raise SchemaError(say("'{key}' must be one number", key=key), self.where)
        return float(value.ravel()[0])


def _model(camera_matrix: np.ndarray, dist: np.ndarray, size, where: str) -> CameraModel:
    """A camera model checked as rotvis checks its own files' (`read_camera_model`)."""
    return read_camera_model(Fields({"camera_matrix": camera_matrix.tolist(),
                                     "dist_coeffs": np.ravel(dist).tolist(),
                                     "image_size": list(np.ravel(size))}, where))


def _opencv_camera(storage, where: str) -> CameraModel:
    nodes = _Storage(storage, where)
    if nodes.has("fisheye_model") and nodes.number("fisheye_model"):
        raise SchemaError(say("a fisheye model: rotvis has OpenCV's standard and rational "
                              "models only"), where)
    return _model(nodes.array("camera_matrix"), nodes.array("distortion_coefficients"),
                  [nodes.number("image_width"), nodes.number("image_height")], where)


def _opencv_rig(storage, where: str) -> tuple[dict[str, CameraModel], dict[str, Pose]]:
    """The cameras and each one's pose in the file's reference camera."""
    nodes = _Storage(storage, where)
    reference = nodes.text("reference")
    suffix = "_camera_matrix"
    names = [key[:-len(suffix)] for key in _top_keys(storage) if key.lower().endswith(suffix)]
    if reference not in names:
        raise SchemaError(say("the reference {reference!r} has no {key}", reference=reference,
                              key=f"{reference}{suffix}"), where)
    cameras, poses = {}, {}
    for name in names:
        cameras[name] = _model(nodes.array(f"{name}_camera_matrix"),
                               nodes.array(f"{name}_distortion_coefficients"),
                               nodes.array(f"{name}_image_size"), f"{where}: {name}")
        if name == reference and not nodes.has(f"{name}_R"):
            poses[name] = Pose.identity()
            continue
        rotation = _rotation(nodes.array(f"{name}_R"), f"{where}: {name}_R")
        translation = nodes.array(f"{name}_T").ravel()
        if translation.size != 3:
            raise SchemaError(say("'{key}' must be three numbers (mm)", key=f"{name}_T"), where)
        poses[name] = Pose(rotation, translation).inverse()  # from x_NAME = R x_ref + T
    return cameras, poses


def _rotation(value: np.ndarray, where: str) -> np.ndarray:
    """A rotation matrix from a 3 x 3 one or a rotation vector (rad), checked."""
    import cv2

    if value.size == 3:
        value = cv2.Rodrigues(value.reshape(3, 1))[0]
    if value.shape != (3, 3) or not np.allclose(value @ value.T, np.eye(3), atol=1e-6) \
            or np.linalg.det(value) < 0:
        raise SchemaError(say("must be a rotation (a 3 x 3 orthonormal matrix or a rotation "
                              "vector)"), where)
    return value


# --- ROS ----------------------------------------------------------------------------------

def _ros_camera(document: dict, where: str) -> tuple[str | None, CameraModel]:
    """The camera's name (None when the file has none) and its model."""
    fields = Fields(document, where)
    model = fields.text("distortion_model", "plumb_bob")
    if model not in ROS_MODELS:
        raise SchemaError(say("distortion model {model!r}: rotvis reads {models}", model=model,
                              models=" and ".join(ROS_MODELS)), where)
    matrix = _ros_matrix(fields.required_sub("camera_matrix"), (3, 3))
    dist = _ros_matrix(fields.required_sub("distortion_coefficients"), None).ravel()
    if dist.size != ROS_MODELS[model]:
        raise SchemaError(say("{model} has {wanted} distortion coefficients, the file {count}",
                              model=model, wanted=ROS_MODELS[model], count=dist.size), where)
    name = document.get("camera_name")
    size = [fields.integer("image_width"), fields.integer("image_height")]
    return (str(name) if name else None), _model(matrix, dist, size, where)


def _ros_matrix(fields: Fields, shape: tuple[int, int] | None) -> np.ndarray:
    """A `{rows, cols, data}` matrix of camera_calibration_parsers."""
    rows, cols = fields.integer("rows"), fields.integer("cols")
    data = fields.array("data")
    if data.size != rows * cols or (shape is not None and (rows, cols) != shape):
        raise SchemaError(say("must be a {rows} x {cols} matrix of {count} numbers", rows=rows,
                              cols=cols, count=rows * cols) if shape is None
                          else say("must be a {rows} x {cols} matrix", rows=shape[0],
                                   cols=shape[1]), fields.where)
    return data.reshape(rows, cols)


# --- Kalibr -------------------------------------------------------------------------------

def _kalibr(document: dict, where: str) -> tuple[dict[str, CameraModel], dict[str, Pose]]:
    """The cameras, each named after its rostopic, and each one's pose in cam0's frame
    (mm), from the chain of `T_cn_cnm1`."""
    count = 0
    while f"cam{count}" in document:
        count += 1
    cameras, poses = {}, {}
    in_first = Pose.identity()  # camera n in cam0
    for n in range(count):
        key = f"cam{n}"
        fields = Fields(document[key], f"{where}: {key}")
        for what, wanted in (("camera_model", "pinhole"), ("distortion_model", "radtan")):
            value = fields.text(what)
            if value != wanted:
                raise SchemaError(say("{key} {value!r}: rotvis reads {wanted} only", key=what,
                                      value=value, wanted=wanted),
                                  fields.where)
        fu, fv, pu, pv = fields.array("intrinsics", (4,))
        name = _topic_name(document[key].get("rostopic")) or key
        if name in cameras:
            raise SchemaError(say("a second camera named {camera} (from its rostopic)",
                                  camera=name), fields.where)
        cameras[name] = _model(np.array([[fu, 0, pu], [0, fv, pv], [0, 0, 1]]),
                               fields.array("distortion_coeffs", (4,)),
                               fields.array("resolution", (2,)), fields.where)
        if n:
            step = fields.array("T_cn_cnm1", (4, 4))  # x_n = T x_(n-1), m
            rotation = _rotation(step[:3, :3], f"{fields.where}.T_cn_cnm1")
            in_first = Pose(rotation, step[:3, 3] * MM_PER_M).inverse().then(in_first)
        poses[name] = in_first
    return cameras, poses


def _topic_name(topic: object) -> str | None:
    """The first segment of a rostopic ("/aux1/image_raw" -> "aux1"), or None."""
    if not isinstance(topic, str):
        return None
    segments = [s for s in topic.split("/") if s]
    return segments[0] if len(segments) > 1 else None
