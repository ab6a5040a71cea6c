"""What a simulated image set truly shows: `truth.yaml`, a calibration file of the true
values (the cameras' intrinsics and poses, the registration, the axes, the offset, the
positions), plus the distance left after the simulated move and every frame's true
board pose.

It loads as any calibration (`--calib truth.yaml` lends the true intrinsics); every
section in it is marked simulated and made "by rotvis simulate".
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from core.calibration.cameras import CameraIntrinsics
from core.calibration.document import Calibration, load_calibration
from core.calibration.localization import LocalizationSection, LocatedPosition
from core.calibration.offset import OffsetFigures, OffsetSection
from core.calibration.provenance import ImageSetRef, Provenance
from core.calibration.rig import Registration, RigSection
from core.calibration.turntable import AxesInFrame, AxisEstimate, TurntableSection
from core.geometry.estimates import CameraPose
from core.geometry.kinematics import Pose, miss_distance_mm, skew_angle_deg

TRUTH_FILE = "truth.yaml"
AFTER_MOVE_KEY, FRAMES_KEY = "offset_after_move", "frames"  # truth.yaml's own keys


@dataclass
class TruthParts:
    """The truths a scenario's plan gathers, put together by `truth_calibration`."""

    offset: OffsetFigures | None = None
    after_move: dict | None = None  # distance_mm, alignment_error_mm
    main_in_reference: Pose | None = None
    aux_poses: dict[str, Pose] = field(default_factory=dict)
    positions: dict[str, np.ndarray] = field(default_factory=dict)
    turntable: bool = False  # whether the scenario shows the turntable's axes


@dataclass(frozen=True)
class Truth:
    """A simulated set's truth: the calibration of true values, the distance to the axis
    left after the simulated move (mm), and the frames' true poses (as written)."""

    calibration: Calibration
    distance_after_move_mm: float | None = None


def load_truth(folder: str | os.PathLike) -> Truth | None:
    """The truth of the simulated set in `folder`, or None when it has none."""
    path = Path(folder) / TRUTH_FILE
    if not path.is_file():
        return None
    calibration = load_calibration(path)
    after = calibration.extra.get(AFTER_MOVE_KEY)
    distance = after.get("distance_mm") if isinstance(after, dict) else None
    return Truth(calibration, float(distance) if distance is not None else None)


def truth_calibration(rig, cameras: list[str], parts: TruthParts, reference: str,
                      image_set: ImageSetRef, frames: list[dict], scenario: str,
                      seed: int) -> Calibration:
    """The calibration of `parts`, true values of `rig` (a `core.twin.rig.Rig`) for the
    `cameras` the set has, every section simulated, with truth.yaml's own keys."""
    def stamp() -> dict:
        return {"provenance": Provenance.new(
            f"rotvis simulate {scenario} --seed {seed} (the truth)", simulated=True,
            image_set=image_set)}

    sections: list = [CameraIntrinsics(name=name, model=rig.cameras[name].model, **stamp())
                      for name in cameras]
    zero = np.zeros((6, 6))
    if parts.aux_poses:
        sections.append(RigSection(reference=reference, cameras={
            name: CameraPose(pose, zero) for name, pose in parts.aux_poses.items()
            if name != reference}, **stamp()))
    if parts.main_in_reference is not None:
        sections.append(Registration(reference=reference,
                                     main=CameraPose(parts.main_in_reference, zero), **stamp()))
    if parts.turntable:
        table = rig.turntable
        sections.append(TurntableSection(
            axes=AxesInFrame("main", AxisEstimate(table.pan), AxisEstimate(table.tilt)),
            reading_noise_deg=table.reading_noise_deg,
            skew_deg=skew_angle_deg(table.pan, table.tilt),
            miss_distance_mm=miss_distance_mm(table.pan, table.tilt),
            extra={"reading_offset_deg": list(table.reading_offset_deg)}, **stamp()))
    if parts.offset is not None:
        sections.append(OffsetSection(figures=parts.offset, **stamp()))
    if parts.positions:
        sections.append(LocalizationSection(positions={
            name: LocatedPosition(xyz) for name, xyz in parts.positions.items()}, **stamp()))
    extra: dict = {FRAMES_KEY: frames}
    if parts.after_move is not None:
        extra = {AFTER_MOVE_KEY: parts.after_move, **extra}
    return Calibration(extra=extra).with_results(sections)
