"""The procedures of a calibration, run in order on one image set (batch mode).

Each step takes the image set and the calibration so far, and returns the
sections it adds; `run_batch` chains them and the command line, the tests and the
desktop application all call the same functions. Steps, in order: intrinsics
(this version); the rig, axes, offset and localization steps join them here.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from core.calibfile import load_calibration, merge_calibration, new_calibration
from core.detection import Detection, detect_files
from core.errors import InputError, TargetNotFound
from core.imageset import ImageSet
from core.intrinsics import IntrinsicsOptions, IntrinsicsResult, calibrate_intrinsics
from core.jobs import Job, Progress

STEPS = ("intrinsics",)


@dataclass
class StepReport:
    """What one step computed: its calibration sections and its warnings."""

    sections: dict
    warnings: list[str] = field(default_factory=list)
    intrinsics: dict[str, IntrinsicsResult] = field(default_factory=dict)
    detections: list[Detection] = field(default_factory=list)


@dataclass
class BatchReport:
    calibration: dict
    steps: dict[str, StepReport]
    notes: list[str] = field(default_factory=list)  # warnings about the set as a whole

    @property
    def warnings(self) -> list[str]:
        return self.notes + [w for report in self.steps.values() for w in report.warnings]


def supplied_calibration(imageset: ImageSet, calib_path: str | os.PathLike | None) -> dict:
    """Earlier results given with the set: its `calibration` file, the cameras' `intrinsics`
    files, then `calib_path` (the command line's --calib), later ones winning."""
    doc = new_calibration()
    if imageset.calibration:
        doc = merge_calibration(doc, load_calibration(imageset.path_of(imageset.calibration)))
    for name, entry in imageset.cameras.items():
        if entry.intrinsics:
            path = imageset.path_of(entry.intrinsics)
            cameras = load_calibration(path).get("cameras", {})
            if name in cameras:
                chosen = cameras[name]
            elif len(cameras) == 1:
                chosen = next(iter(cameras.values()))
            else:
                raise InputError(f"holds no camera named {name!r} (it has: "
                                 f"{', '.join(cameras) or 'none'})", str(path))
            doc = merge_calibration(doc, {"cameras": {name: chosen}})
    if calib_path:
        doc = merge_calibration(doc, load_calibration(calib_path))
    return doc


def intrinsics_step(imageset: ImageSet, options: IntrinsicsOptions = IntrinsicsOptions(),
                    cameras: list[str] | None = None, workers: int | None = None,
                    cache_folder: str | None = None) -> Job[StepReport]:
    """Calibrate every camera that has `intrinsics` frames (or those named in `cameras`)."""
    frames = imageset.frames_of("intrinsics")
    if cameras:
        for name in cameras:
            if name not in imageset.cameras:
                raise InputError(f"no camera {name!r} in the image set (it has: "
                                 f"{', '.join(imageset.cameras)})")
        frames = [f for f in frames if f.camera in cameras]
    if not frames:
        raise InputError("the image set has no intrinsics frames"
                         + (f" for {', '.join(cameras)}" if cameras else ""))
    tasks = [(str(imageset.path_of(f.image)), imageset.targets[f.target], f.image)
             for f in frames]
    detections = yield from detect_files(tasks, workers=workers, cache_folder=cache_folder,
                                         stage="detecting targets")
    report = StepReport(sections={"cameras": {}}, detections=detections)
    for d in detections:
        if not d.found:
            report.warnings.append(f"{_display_path(imageset.path_of(d.image))}: {d.reason}")
    for name in dict.fromkeys(f.camera for f in frames):
        pairs = [(d, imageset.targets[f.target])
                 for f, d in zip(frames, detections, strict=True) if f.camera == name]
        if not any(d.found for d, _ in pairs):
            targets = ", ".join(sorted({f"{f.target} ({_describe(imageset.targets[f.target])})"
                                        for f in frames if f.camera == name}))
            raise TargetNotFound(f"the target {targets} was found in none of its "
                                 f"{len(pairs)} images: check the target's type and grid",
                                 f"camera {name}")
        yield Progress(f"calibrating {name}", 0, 1, name)
        result = calibrate_intrinsics(pairs, options, camera_name=name)
        report.intrinsics[name] = result
        report.warnings.extend(result.warnings)
        report.warnings.extend(f"{image}: rejected as an outlier ({rms:.3f} px RMS)"
                               for image, rms in result.rejected_views.items())
        report.sections["cameras"][name] = result.to_section()
    return report


def run_batch(imageset: ImageSet, steps: list[str] | None = None,
              base: dict | None = None, intrinsics_options: IntrinsicsOptions = IntrinsicsOptions(),
              workers: int | None = None, cache_folder: str | None = None,
              cameras: list[str] | None = None) -> Job[BatchReport]:
    """Run every requested step that the set has frames for; returns the merged calibration.

    `cameras` limits the intrinsics step to the cameras named."""
    wanted = steps or [s for s in STEPS if _has_frames(imageset, s)]
    unknown = [s for s in wanted if s not in STEPS]
    if unknown:
        raise InputError(f"unknown step(s) {', '.join(unknown)} (this version runs: "
                         f"{', '.join(STEPS)})")
    if not wanted:
        raise InputError("the image set has no frames for any step this version runs "
                         f"({', '.join(STEPS)})")
    calibration = base if base is not None else new_calibration()
    if "simulated" in imageset.extra:  # never let simulated results pass for measured ones
        calibration = merge_calibration(calibration, {"simulated": imageset.extra["simulated"]})
    reports: dict[str, StepReport] = {}
    for step in [s for s in STEPS if s in wanted]:
        if step == "intrinsics":
            report = yield from intrinsics_step(imageset, intrinsics_options, cameras, workers,
                                                cache_folder)
        reports[step] = report
        calibration = merge_calibration(calibration, report.sections)
    roles_left = sorted({f.role for f in imageset.frames if f.role not in STEPS})
    notes = [f"frames of role(s) {', '.join(roles_left)} are not processed by this version"
             ] if roles_left else []
    return BatchReport(calibration=calibration, steps=reports, notes=notes)


def _has_frames(imageset: ImageSet, step: str) -> bool:
    return bool(imageset.frames_of(step))


def _describe(target) -> str:
    return f"{target.kind} {target.grid[0]}x{target.grid[1]}"


def _display_path(path: Path) -> str:
    try:
        return os.path.relpath(path)
    except ValueError:
        return str(path)
