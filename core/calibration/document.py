"""The calibration file `calibration.yaml` (FORMATS.md section 3): read, merge, write.

A calibration file holds the whole rig; each procedure adds or replaces its own
sections and keeps the others. Within `cameras`, merging is per camera and per
key, so that recomputing a camera's intrinsics keeps its pose from the rig step.
"""

from __future__ import annotations

import copy
import os
from datetime import UTC, datetime

import numpy as np

from core import __version__
from core.errors import InputError
from core.files import check_schema, dump_yaml, plain, read_yaml, write_atomically
from core.geometry.camera import CameraModel

SCHEMA_VERSION = 1
_HEADER = ("rotvis_calibration", "created", "software")


def new_calibration() -> dict:
    return {"rotvis_calibration": SCHEMA_VERSION}


def load_calibration(path: str | os.PathLike) -> dict:
    """Read a calibration file, checking that it is one and that we can read its version."""
    doc = check_schema(read_yaml(path), "rotvis_calibration", SCHEMA_VERSION, path,
                       "calibration file")
    cameras = doc.get("cameras", {})
    if not isinstance(cameras, dict):
        raise InputError("'cameras' must map camera names to their results", str(path))
    for name, entry in cameras.items():
        if not isinstance(entry, dict):
            raise InputError("a camera entry must be a mapping", f"{path}: cameras.{name}")
    return doc


def merge_calibration(base: dict, update: dict) -> dict:
    """A new document: `base` with the sections of `update` added or replacing its own."""
    merged = copy.deepcopy(base)
    for key, value in update.items():
        if key in _HEADER:
            continue
        if key == "cameras":
            cameras = merged.setdefault("cameras", {})
            for name, entry in value.items():
                cameras.setdefault(name, {}).update(copy.deepcopy(entry))
        else:
            merged[key] = copy.deepcopy(value)
    merged["rotvis_calibration"] = SCHEMA_VERSION
    return merged


def save_calibration(path: str | os.PathLike, doc: dict) -> None:
    """Write the document atomically, stamped with the time and this program's version."""
    stamped = {
        "rotvis_calibration": SCHEMA_VERSION,
        "created": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "software": f"rotvis {__version__}",
    }
    stamped.update({k: v for k, v in plain(doc).items() if k not in _HEADER})
    write_atomically(path, dump_yaml(stamped))


def camera_model(doc: dict, name: str, where: str | os.PathLike = "calibration") -> CameraModel:
    """The intrinsics of camera `name` in a calibration document, validated."""
    entry = doc.get("cameras", {}).get(name)
    place = f"{where}: cameras.{name}"
    if entry is None:
        raise InputError("no such camera in the calibration file", place)
    try:
        k = np.asarray(entry["camera_matrix"], float)
        d = np.asarray(entry["dist_coeffs"], float).ravel()
        w, h = (int(v) for v in entry["image_size"])
    except KeyError as exc:
        raise InputError(f"the camera has no intrinsics ({exc.args[0]} missing)", place) from None
    except (TypeError, ValueError):
        raise InputError("intrinsics are malformed (numbers expected)", place) from None
    if k.shape != (3, 3) or not np.all(np.isfinite(k)) or k[0, 0] <= 0 or k[1, 1] <= 0:
        raise InputError("camera_matrix must be a 3x3 matrix with positive focal lengths", place)
    if d.size not in (4, 5, 8, 12, 14) or not np.all(np.isfinite(d)):
        raise InputError(f"dist_coeffs must have 4, 5, 8, 12 or 14 numbers, not {d.size}", place)
    if w <= 0 or h <= 0:
        raise InputError("image_size must be two positive integers", place)
    return CameraModel(k, d, (w, h))


def camera_model_spread(doc: dict, name: str) -> list[CameraModel]:
    """Camera `name` moved by one sigma in each of its main intrinsic unknowns, for
    carrying their uncertainty into what is measured with it: the focal length (fx and
    fy together: they come from the same views and err together), cx, cy. Empty when
    the calibration holds no uncertainties for the camera (given by hand, or the truth)."""
    entry = doc.get("cameras", {}).get(name, {})
    if "focal_std_px" not in entry or "principal_point_std_px" not in entry:
        return []
    model = camera_model(doc, name)
    (fx_std, fy_std), (cx_std, cy_std) = entry["focal_std_px"], entry["principal_point_std_px"]

    def moved(changes: dict) -> CameraModel:
        k = model.camera_matrix.copy()
        for index, amount in changes.items():
            k[index] += amount
        return CameraModel(k, model.dist_coeffs, model.image_size)

    return [moved({(0, 0): fx_std, (1, 1): fy_std}), moved({(0, 2): cx_std}),
            moved({(1, 2): cy_std})]
