"""The frames a step reads, detected: which of them gave their target, and a warning
naming each image that did not."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from core.detection.images import Detection, detect_files
from core.errors import InputError
from core.formats.imageset import Frame, ImageSet
from core.jobs import Job


@dataclass
class Detected:
    """The frames of one step after detection: `found` pairs each frame whose target was
    found with its detection; `detections` holds every one, in the frames' order."""

    found: list[tuple[Frame, Detection]]
    detections: list[Detection]
    warnings: list[str]

    def of_role(self, role: str) -> list[tuple[Frame, Detection]]:
        return [(f, d) for f, d in self.found if f.role == role]


def detect_frames(imageset: ImageSet, frames: list[Frame], stage: str,
                  workers: int | None, cache_folder: str | None,
                  missing: str = "frame left out") -> Job[Detected]:
    """Detect the target of every frame (on a process pool, cached); a frame whose target
    is not found is left out with a warning `path: reason; missing`."""
    tasks = [(str(imageset.path_of(f.image)), imageset.targets[f.target], f.image)
             for f in frames]
    detections = yield from detect_files(tasks, workers=workers, cache_folder=cache_folder,
                                         stage=stage)
    found, warnings = [], []
    for frame, detection in zip(frames, detections, strict=True):
        if detection.found:
            found.append((frame, detection))
        else:
            warnings.append(f"{display_path(imageset.path_of(detection.image))}: "
                            f"{detection.reason}" + (f"; {missing}" if missing else ""))
    return Detected(found, detections, warnings)


def one_target(imageset: ImageSet, names, what: str):
    """The one target that frames of `what` show; InputError when they show several."""
    names = sorted(set(names))
    if len(names) > 1:
        raise InputError(f"{what} frames show several targets ({', '.join(names)}): one "
                         "board per role")
    return imageset.targets[names[0]]


def display_path(path: Path) -> str:
    """A path as the user gave it, relative to the working folder where it can be."""
    try:
        return os.path.relpath(path)
    except ValueError:
        return str(path)
