"""The next view a live intrinsics capture needs, as the budget of the focal lengths
says: the σ that the views taken so far will give the camera's fx and fy, whether it
meets the requirement, and which view of the board would lower it most.

The views so far are calibrated quickly (OpenCV's `calibrateCamera`, standard model) for
a camera model and a corner noise; at that model their points are predicted by the
joint adjustment's prediction (`core.planning.prediction`, the camera's intrinsics
computed from these views alone). The candidates for the next view are the twin's
operator's poses for this camera and board (`core.twin.poses.board_views`: tilted about
varied axes, at the image's corners, edges and centre), each projected through the
model and predicted with the views so far; the one that lowers the larger of the focal
lengths' σ most is asked for, in the capture guide's words (where in the image, which
edge turned away).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from core.calibration.cameras import CameraIntrinsics
from core.calibration.document import Calibration
from core.calibration.provenance import Provenance
from core.detection.images import Detection
from core.formats.imageset import CameraEntry, Frame, ImageSet
from core.geometry.camera import CameraModel
from core.geometry.kinematics import Pose
from core.geometry.targets import Target
from core.planning.noises import Noises
from core.planning.prediction import Prediction, predict

CANDIDATES = 24  # next views weighed
LEAST_VIEWS = 4  # views before a prediction: fewer leave the model's start unsure
BOARD = "board"


@dataclass(frozen=True)
class ViewAdvice:
    """What the views so far give the focal lengths: the larger of fx's and fy's σ as the
    calibration will write it at most 19 times in 20 (`written_ppm`, parts per million
    of fx), whether that meets `limit_ppm`, and, where it does not, the next view asked
    for (the board's pose in the camera, x_camera = R x_board + t in mm; its points as the
    quick model projects them, N x 2 px; its region of the image and the edge turned
    away, as `core.procedures.capture_guide` names them) and the σ with it
    (`next_ppm`)."""

    views: int
    written_ppm: float
    limit_ppm: float
    met: bool
    next_pose: Pose | None = None
    next_points: np.ndarray | None = None
    next_region: str | None = None
    next_tilt: str | None = None
    next_ppm: float | None = None


def quick_model(target: Target, views: list[np.ndarray], image_size: tuple[int, int]
                ) -> tuple[CameraModel, float]:
    """The camera model the views so far give (OpenCV's standard model) and their corner
    noise (px, per coordinate: the RMS reprojection error over sqrt 2)."""
    import cv2

    board = target.object_points().astype(np.float32)
    rms, k, d, _, _ = cv2.calibrateCamera([board] * len(views),
                                          [v.astype(np.float32) for v in views],
                                          tuple(image_size), None, None)
    return CameraModel(k, d.ravel(), tuple(image_size)), float(rms) / np.sqrt(2)


def predict_views(camera: str, model: CameraModel, target: Target,
                  views: list[np.ndarray], noise_px: float) -> Prediction:
    """The prediction of camera `camera`'s intrinsics from views of `target` whose points
    are `views` (each N x 2 px), at `model` and a corner noise of `noise_px`."""
    frames = [Frame(f"view/{k}", camera, BOARD, "intrinsics") for k in range(len(views))]
    detections = [Detection(f.image, True, image_size=tuple(model.image_size),
                            points_px=np.asarray(points, float),
                            ids=np.arange(len(points)))
                  for f, points in zip(frames, views, strict=True)]
    imageset = ImageSet(folder=Path("."), targets={BOARD: target},
                        cameras={camera: CameraEntry()}, frames=frames)
    section = CameraIntrinsics(name=camera, model=model, provenance=Provenance.new(
        "the live capture's plan", simulated=False))
    return predict(imageset, list(zip(frames, detections, strict=True)),
                   Calibration().with_results([section]), Noises(noise_px, 1.0))  # no readings


def focal_ppm(prediction: Prediction, camera: str) -> float:
    """The larger of fx's and fy's σ as written at most 19 times in 20, in ppm of fx."""
    fx = prediction.calibration.cameras[camera].model.camera_matrix[0, 0]
    return max(prediction.written_at_most(f"intrinsics.{camera}.{axis}")
               for axis in ("fx", "fy")) / fx * 1e6


def advise(camera: str, target: Target, views: list[np.ndarray],
           image_size: tuple[int, int], limit_ppm: float, seed: int = 0) -> ViewAdvice:
    """What the `views` so far (at least LEAST_VIEWS, each the board's whole grid of
    points, px) give camera `camera`'s focal lengths against `limit_ppm`, and the next
    view to take where they fall short (see the module); `seed` draws the candidates."""
    from core.procedures.capture_guide import REGIONS, tilt_direction
    from core.twin.poses import board_views

    if len(views) < LEAST_VIEWS:
        raise ValueError(f"{len(views)} views: the budget is predicted from {LEAST_VIEWS} on")
    model, noise_px = quick_model(target, views, image_size)
    now = focal_ppm(predict_views(camera, model, target, views, noise_px), camera)
    if now <= limit_ppm:
        return ViewAdvice(len(views), now, limit_ppm, True)
    best = None
    for rotation, translation in board_views(model, target, CANDIDATES,
                                             np.random.default_rng(seed)):
        points = model.project(target.object_points() @ rotation.T + translation)
        ppm = focal_ppm(predict_views(camera, model, target, [*views, points], noise_px),
                        camera)
        if best is None or ppm < best[0]:
            best = (ppm, Pose(rotation, translation), points)
    ppm, pose, points = best
    width, height = image_size
    centre = points.mean(axis=0)
    region = REGIONS[(min(int(3 * centre[0] / width), 2), min(int(3 * centre[1] / height), 2))]
    return ViewAdvice(len(views), now, limit_ppm, False, pose, points, region,
                      tilt_direction(points, target.pattern_size, width), ppm)
