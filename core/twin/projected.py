"""A scenario's frames as the detector would give them, without rendering: each planned
frame's target points projected through the true camera, plus white noise on every
coordinate (and, for circle grids, the bias of the dots' ellipse centres, as a detector
of centres sees it).

For tests and benchmarks of what comes after detection (the joint adjustment's honesty
over many seeds, its speed on thousands of frames): the same rig, poses and readings as
`rotvis simulate`, at a fraction of the cost, with a noise that is known.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from core.calibration.document import Calibration
from core.calibration.provenance import ImageSetRef
from core.detection.images import Detection
from core.formats.imageset import CameraEntry, Frame, ImageSet
from core.twin.rig import Rig, default_rig
from core.twin.scenarios import REFERENCE, SCENARIOS, Plan, SimulationOptions, adjusted_rig
from core.twin.truth import truth_calibration

DEFAULT_NOISE_PX = 0.02  # about what the twin's rendered corners show


@dataclass
class ProjectedSet:
    """The frames and their detections, the set they form (not written anywhere), the
    truth as a calibration, and the distance to the axis left after the offset check's
    move (mm, when the scenario has one)."""

    imageset: ImageSet
    frames: list[tuple[Frame, Detection]]
    truth: Calibration
    distance_after_move_mm: float | None


def projected_set(name: str, seed: int, noise_px: float = DEFAULT_NOISE_PX,
                  options: SimulationOptions | None = None,
                  rig: Rig | None = None) -> ProjectedSet:
    """Scenario `name` of seed `seed` (the frames `rotvis simulate` would render), its
    points projected with `noise_px` (px, per coordinate) of noise."""
    from core.geometry.circle_bias import ellipse_centre_bias_px

    options = options or SimulationOptions()
    rig = adjusted_rig(rig or default_rig(), options)
    plan = Plan()
    rng = np.random.default_rng(seed)
    SCENARIOS[name].plan(rig, options, rng, plan)
    noise = np.random.default_rng([seed, 1])
    frames = []
    for shot in plan.shots:
        target = plan.targets[shot.frame.target]
        model = rig.cameras[shot.frame.camera].model
        points = target.object_points()
        pose = shot.board_in_camera
        pixels = model.project(pose.apply(points))
        if target.kind in ("circles", "acircles"):
            pixels = pixels + ellipse_centre_bias_px(model.camera_matrix, pose.R, pose.t,
                                                     points[:, :2], target.dot_diameter_mm / 2)
        pixels = pixels + noise.normal(0.0, noise_px, pixels.shape)
        frames.append((shot.frame, Detection(shot.frame.image, True,
                                             image_size=model.image_size, points_px=pixels,
                                             ids=np.arange(len(points)))))
    cameras = list(dict.fromkeys(s.frame.camera for s in plan.shots))
    imageset = ImageSet(folder=Path("."), targets=plan.targets,
                        cameras={c: CameraEntry() for c in cameras},
                        frames=[s.frame for s in plan.shots],
                        extra={"simulated": {"scenario": name, "seed": seed}})
    truth = truth_calibration(rig, cameras, plan.truth, REFERENCE,
                              ImageSetRef(Path("projected").resolve(), "0" * 64),
                              [s.truth for s in plan.shots], name, seed)
    after = plan.truth.after_move
    return ProjectedSet(imageset, frames, truth,
                        None if after is None else float(after["distance_mm"]))
