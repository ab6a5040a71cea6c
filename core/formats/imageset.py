"""Image sets: a folder of images and its manifest `imageset.yaml` (FORMATS.md section 2).

`load_imageset` validates the whole manifest before anything runs, so that a typo
in frame 900 is reported at once with its place, not after an hour of detection.
Image files themselves are checked later, one by one: a missing image among many
is a warning, not a failure.
"""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

from core.errors import InputError
from core.files import (
    MOST_IMAGE_BYTES,
    check_schema,
    dump_yaml,
    read_regular,
    read_yaml,
    write_atomically,
)
from core.geometry.targets import Target
from core.messages import say

SCHEMA_VERSION = 1
ROLES = ("intrinsics", "rig", "register", "axis-pan", "axis-tilt", "offset", "offset-verify",
         "localize")
_FRAME_KEYS = {"image", "camera", "target", "role", "shot", "pan_deg", "tilt_deg", "position",
               "camera_timestamp_ns", "frame_counter"}


@dataclass(frozen=True)
class Frame:
    """One image of the set. `image` is relative to the manifest's folder; angles in degrees."""

    image: str
    camera: str
    target: str
    role: str
    shot: int | None = None
    pan_deg: float | None = None
    tilt_deg: float | None = None
    position: str | None = None
    camera_timestamp_ns: int | None = None  # the camera's clock when it took the image
    frame_counter: int | None = None  # the camera's count of its frames

    def to_spec(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if v is not None}


@dataclass(frozen=True)
class CameraEntry:
    """A camera of the set; `intrinsics` is an optional calibration file (relative path)."""

    intrinsics: str | None = None


@dataclass
class ImageSet:
    """A loaded manifest. `folder` is where relative paths start."""

    folder: Path
    targets: dict[str, Target]
    cameras: dict[str, CameraEntry]
    frames: list[Frame] = field(default_factory=list)
    calibration: str | None = None
    extra: dict = field(default_factory=dict)  # keys of newer or other writers, kept on save
    manifest_name: str = "imageset.yaml"
    outside: tuple[str, ...] = ()  # the paths it names outside its folder (allowed on load)

    @property
    def manifest(self) -> Path:
        return self.folder / self.manifest_name

    @property
    def simulated(self) -> bool:
        """Whether the twin took the images (its manifests say so)."""
        return "simulated" in self.extra

    def path_of(self, relative: str) -> Path:
        return self.folder / relative

    def sha256(self) -> str:
        """The SHA-256 of the manifest file and of every image it names (each by its path
        and its content; a missing image as missing), in the manifest's order: what a
        result's provenance keeps to tell whether its images are still the same."""
        digest = hashlib.sha256()
        try:
            digest.update(self.manifest.read_bytes())
        except OSError:
            digest.update(b"no manifest")
        for image in dict.fromkeys(f.image for f in self.frames):
            digest.update(image.encode() + b"\0")
            try:
                digest.update(hashlib.sha256(read_regular(self.path_of(image),
                                                          MOST_IMAGE_BYTES)).digest())
            except OSError:
                digest.update(b"missing")
        return digest.hexdigest()

    def frames_of(self, role: str, camera: str | None = None) -> list[Frame]:
        return [f for f in self.frames
                if f.role == role and (camera is None or f.camera == camera)]

    def to_document(self) -> dict:
        doc: dict = {"rotvis_imageset": SCHEMA_VERSION}
        if self.calibration:
            doc["calibration"] = self.calibration
        doc["targets"] = {name: t.to_spec() for name, t in self.targets.items()}
        doc["cameras"] = {name: ({"intrinsics": c.intrinsics} if c.intrinsics else {})
                          for name, c in self.cameras.items()}
        doc.update(self.extra)
        doc["frames"] = [f.to_spec() for f in self.frames]
        return doc

    def save(self, path: str | os.PathLike | None = None) -> Path:
        """Write the manifest atomically (default: its own, `folder/imageset.yaml` for a new
        set)."""
        path = Path(path) if path else self.manifest
        write_atomically(path, dump_yaml(self.to_document()))
        return path


def load_imageset(path: str | os.PathLike, allow_outside: bool = False) -> ImageSet:
    """Read and validate a manifest; `path` is the YAML file or the folder holding it.

    Every file it names (images, the calibration and intrinsics files) must lie inside
    its folder once resolved (no absolute path, `..` or symbolic link out of it), unless
    `allow_outside`; then `ImageSet.outside` lists those that do not: a manifest from
    elsewhere cannot make rotvis read any file it likes."""
    path = Path(path)
    if path.is_dir():
        path = path / "imageset.yaml"
    doc = check_schema(read_yaml(path), "rotvis_imageset", SCHEMA_VERSION, path,
                       say("image set"))
    where = str(path)

    targets_spec = doc.get("targets")
    if not isinstance(targets_spec, dict) or not targets_spec:
        raise InputError(say("'targets' must map target names to their descriptions"), where)
    targets = {str(n): Target.from_spec(s, f"{where}: targets.{n}")
               for n, s in targets_spec.items()}

    cameras_spec = doc.get("cameras")
    if not isinstance(cameras_spec, dict) or not cameras_spec:
        raise InputError(say("'cameras' must map camera names to their entries"), where)
    cameras = {}
    for name, spec in cameras_spec.items():
        spec = spec or {}
        if not isinstance(spec, dict):
            raise InputError(say("a camera entry must be a mapping"), f"{where}: cameras.{name}")
        intrinsics = spec.get("intrinsics")
        if intrinsics is not None and not isinstance(intrinsics, str):
            raise InputError(say("intrinsics must be a file path"), f"{where}: cameras.{name}")
        cameras[str(name)] = CameraEntry(intrinsics=intrinsics)

    frames_spec = doc.get("frames")
    if not isinstance(frames_spec, list):
        raise InputError(say("'frames' must be a list"), where)
    frames = [_frame(spec, f"{where}: frames[{i}]", targets, cameras)
              for i, spec in enumerate(frames_spec)]

    calibration = doc.get("calibration")
    if calibration is not None and not isinstance(calibration, str):
        raise InputError(say("'calibration' must be a file path"), where)
    known = {"rotvis_imageset", "calibration", "targets", "cameras", "frames"}
    extra = {k: v for k, v in doc.items() if k not in known}
    named = [(f"frames[{i}]", f.image) for i, f in enumerate(frames)]
    named += [(f"cameras.{n}", c.intrinsics) for n, c in cameras.items() if c.intrinsics]
    named += [("calibration", calibration)] if calibration else []
    for key, name in named:
        if "\0" in name:
            raise InputError(say("{name!r} holds a NUL byte, which no file name can",
                                 name=name), f"{where}: {key}")
    outside = [(key, name) for key, name in named if not _inside(path.parent, name)]
    if outside and not allow_outside:
        key, name = outside[0]
        raise InputError(say("{name} is outside the set's folder{more}: rotvis reads only the "
                             "set's own files (--allow-outside to read them anyway)",
                             name=name, more=_and_more(len(outside))), f"{where}: {key}")
    return ImageSet(folder=path.parent, targets=targets, cameras=cameras, frames=frames,
                    calibration=calibration, extra=extra, manifest_name=path.name,
                    outside=tuple(dict.fromkeys(name for _, name in outside)))


def _inside(folder: Path, name: str) -> bool:
    """Whether the file `name` (relative to `folder`) is inside it, links resolved. A
    link that loops leads nowhere, so reads nothing: it counts as inside, and its frame
    is left out when it is read (too many levels of symbolic links)."""
    try:
        return (folder / name).resolve().is_relative_to(folder.resolve())
    except (RuntimeError, OSError):  # Python 3.11's "Symlink loop", a later one's ELOOP
        return True


def _and_more(count: int) -> str:
    return say(" (and {count} more)", count=count - 1) if count > 1 else ""


def _frame(spec: object, where: str, targets: dict, cameras: dict) -> Frame:
    if not isinstance(spec, dict):
        raise InputError(say("a frame must be a mapping"), where)
    unknown = set(spec) - _FRAME_KEYS
    if unknown:
        raise InputError(say("unknown key(s) {keys}", keys=", ".join(sorted(map(str, unknown)))),
                         where)
    image = spec.get("image")
    if not isinstance(image, str) or not image:
        raise InputError(say("'image' must be a file path"), where)
    if spec.get("camera") not in cameras:
        raise InputError(say("unknown camera {name!r} (the set has: {cameras})",
                             name=spec.get("camera"), cameras=", ".join(cameras)), where)
    if spec.get("target") not in targets:
        raise InputError(say("unknown target {name!r} (the set has: {targets})",
                             name=spec.get("target"), targets=", ".join(targets)), where)
    if spec.get("role") not in ROLES:
        raise InputError(say("unknown role {role!r} (known: {roles})", role=spec.get("role"),
                             roles=", ".join(ROLES)), where)
    for key in ("pan_deg", "tilt_deg"):
        value = spec.get(key)
        if value is not None and (isinstance(value, bool) or not isinstance(value, int | float)
                                  or not math.isfinite(value)):
            raise InputError(say("{key} must be a finite number of degrees, got {value!r}", key=key,
                                 value=value), where)
    for key in ("shot", "camera_timestamp_ns", "frame_counter"):
        value = spec.get(key)
        if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
            raise InputError(say("{key} must be an integer, got {value!r}", key=key,
                                 value=value), where)
    shot = spec.get("shot")
    position = spec.get("position")
    return Frame(
        image=image, camera=spec["camera"], target=spec["target"], role=spec["role"],
        shot=shot,
        pan_deg=None if spec.get("pan_deg") is None else float(spec["pan_deg"]),
        tilt_deg=None if spec.get("tilt_deg") is None else float(spec["tilt_deg"]),
        position=None if position is None else str(position),
        camera_timestamp_ns=spec.get("camera_timestamp_ns"),
        frame_counter=spec.get("frame_counter"),
    )
