"""What a localized position will measure before it is captured: the one-sigma of a
position from the shots planned at one turntable reading, through the calibration so
far (its main camera's intrinsics and its axes, with their covariance, as the Locate
step takes them), and the fewest shots that reach a requirement. The localize wizard's
capture page shows it for the target the camera sees now.

The shots are the target's points as the camera sees them now (its detection: the
expected image, to the detector's noise), each shot a frame of its own with its own
reading errors, predicted by the joint adjustment's prediction (`core.planning.
prediction`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from core.calibration.document import Calibration
from core.calibration.localization import LocalizationSection, LocatedPosition
from core.calibration.provenance import Provenance
from core.detection.images import Detection
from core.errors import InputError
from core.formats.imageset import CameraEntry, Frame, ImageSet
from core.planning.noises import Noises
from core.planning.prediction import Prediction, Share, predict

MOST_SHOTS = 64  # of one position: the search stops there
PLANNED = "planned"  # the planned position's name in the prediction
TARGET = "target"


@dataclass(frozen=True)
class PositionPlan:
    """The fewest `shots` of a position whose one-sigma (`sigma_mm`, mm) the calibration
    will write at most `written_at_most_mm` 19 times in 20, within the requirement
    (`met`; else the most shots, MOST_SHOTS), and the largest share of its variance
    there (what limits it)."""

    shots: int
    sigma_mm: float
    written_at_most_mm: float
    met: bool
    largest: Share


def predict_position(calibration: Calibration, target, points_px: np.ndarray,
                     image_size: tuple[int, int], pan_deg: float, tilt_deg: float,
                     shots: int, noises: Noises) -> Prediction:
    """The prediction of a position of `target` (a circle grid) whose points the main
    camera sees at `points_px` (N, 2, px, in the target's order) at the readings
    `pan_deg`, `tilt_deg`, from `shots` shots there, through `calibration`'s main
    camera and turntable sections (given: not calibrated again); InputError where the
    calibration lacks one of them, and StaleInput where one is stale (as Locate refuses
    them: `core.pipeline.localize.check_inputs`)."""
    from core.pipeline.localize import check_inputs

    check_inputs(calibration)  # as Locate will take them: present, current, in main
    cameras = [calibration.cameras["main"]]
    table = calibration.turntable
    if table is None:  # the offset step's pan axis alone: no joint section to give
        raise InputError("a position's σ is planned through calibration.yaml's turntable "
                         "axes: calibrate them first (the axes step)")
    frames = [Frame(f"planned/{shot}", "main", TARGET, "localize", shot=shot, pan_deg=pan_deg,
                    tilt_deg=tilt_deg, position=PLANNED) for shot in range(shots)]
    detections = [Detection(f.image, True, image_size=tuple(image_size),
                            points_px=np.asarray(points_px, float),
                            ids=np.arange(len(points_px))) for f in frames]
    imageset = ImageSet(folder=Path("."), targets={TARGET: target},
                        cameras={"main": CameraEntry()}, frames=frames)
    placeholder = LocalizationSection(
        positions={PLANNED: LocatedPosition(np.zeros(3))},
        provenance=Provenance.new("the position's plan", simulated=calibration.simulated))
    expected = Calibration().with_results([*cameras, table, placeholder])
    given = frozenset(s.address for s in (*cameras, table))
    return predict(imageset, list(zip(frames, detections, strict=True)), expected, noises,
                   given)


def plan_position(calibration: Calibration, target, points_px: np.ndarray,
                  image_size: tuple[int, int], pan_deg: float, tilt_deg: float,
                  limit_mm: float, noises: Noises) -> PositionPlan:
    """The fewest shots of the position seen at `points_px` (`predict_position`) whose
    σ, as the calibration will write it 19 times in 20, is within `limit_mm`: the shots
    doubled from one until it is, then halved back to the fewest (the σ falls with the
    shots); MOST_SHOTS, not met, where even those are not enough."""
    name = f"positions.{PLANNED}_mm"

    def judged(shots: int) -> PositionPlan:
        prediction = predict_position(calibration, target, points_px, image_size, pan_deg,
                                      tilt_deg, shots, noises)
        at_most = prediction.written_at_most(name)
        return PositionPlan(shots, prediction.sigmas[name].value, at_most,
                            at_most <= limit_mm, prediction.budget(name)[0])

    low, plan = 0, judged(1)
    while not plan.met and plan.shots < MOST_SHOTS:
        low, plan = plan.shots, judged(min(2 * plan.shots, MOST_SHOTS))
    high = plan
    while high.met and high.shots - low > 1:
        middle = judged((low + high.shots) // 2)
        low, high = (low, middle) if middle.met else (middle.shots, high)
    return high
