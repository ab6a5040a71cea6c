"""Closed-loop alignment of the optical centre onto the pan axis (seed 000): measure the
offset over a sweep, move the translation stage under the camera by the computed
amount, and measure again, until the distance is inside the tolerance or the steps run
out; every measurement is logged.

The stage's axes are named in the camera's own frame: `stage_axes` maps "x", "y", "z"
(the main camera's axes) to the stage controller's axis names, with `stage_signs` +1
where a positive stage move carries the camera along the camera axis, -1 against it.
A component the stage cannot move (no axis for it) is reported in each step's entry
and left for the operator.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from core.acquisition.motion import check_within_limits
from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel
from core.geometry.targets import Target
from core.jobs import Job, Progress


@dataclass(frozen=True)
class AlignmentResult:
    """`converged` when the last measured distance is inside the tolerance; `log`: one
    entry per measurement (distance and its sigma, the move asked for, the stage's
    positions before it); `estimate` and `views`: the last measurement's fit and frames
    (`core.procedures.offset`'s), the camera where the loop left it."""

    converged: bool
    distance_mm: float
    log: list[dict] = field(default_factory=list)
    estimate: object | None = None
    views: tuple = ()


def align(turntable, pan_axis: str, stage, stage_axes: dict[str, str], camera,
          model: CameraModel, target: Target, angles_deg: list[float], tolerance_mm: float,
          max_steps: int = 5, settle_s: float = 0.1,
          stage_signs: dict[str, float] | None = None,
          log: list[dict] | None = None) -> Job[AlignmentResult]:
    """The loop. `turntable`, `stage`: `core.acquisition.motion.MotionController`s; `camera`: a
    `core.acquisition.capture.Camera` on the turntable, `model` its intrinsics; `angles_deg`: the
    pan readings of each sweep (a few degrees either side of where it sees `target`).
    `log`, when given, receives each measurement as it is made (so that a caller keeps
    them when a device fails half way)."""
    from core.detection.points import NotFound, detect_target
    from core.procedures.offset import OffsetView, coordinate_transformation, joint_fit

    check_within_limits(turntable, pan_axis, angles_deg)
    signs = {c: 1.0 for c in stage_axes} | (stage_signs or {})
    log = [] if log is None else log
    total = max_steps + 1
    frames = len(angles_deg)
    for step in range(total):
        views = []
        for k, angle in enumerate(angles_deg):
            yield Progress("measuring the offset", step * frames + k, total * frames)
            turntable.move_to(pan_axis, angle)
            time.sleep(settle_s)
            reading = turntable.position(pan_axis)
            try:
                points, ids, _ = detect_target(camera.grab().image, target)
            except NotFound:
                continue  # out of view at this angle: the other frames still measure
            views.append(OffsetView(f"step {step} frame {k}", reading, ids, points))
        if len(views) < 3:
            raise DegenerateGeometry(f"step {step}: the target was found in {len(views)} of "
                                     f"{len(angles_deg)} frames; the fit needs 3")
        done = (step + 1) * frames - 1
        estimate = yield from _stoppable(
            lambda views=views: joint_fit(model, target, views,
                                          start=coordinate_transformation(model, target,
                                                                          views)),
            Progress("measuring the offset", done, total * frames))
        move = np.asarray(estimate.move_camera_mm, float)
        entry = {"step": step, "distance_mm": estimate.distance_mm,
                 "distance_std_mm": estimate.distance_std_mm,
                 "move_camera_mm": move.tolist(), "frames": len(views),
                 "stage_mm": {c: stage.position(a) for c, a in stage_axes.items()},
                 "left_for_the_operator_mm": {c: float(move["xyz".index(c)])
                                              for c in "xyz" if c not in stage_axes}}
        log.append(entry)
        if estimate.distance_mm <= tolerance_mm:
            return AlignmentResult(True, estimate.distance_mm, log, estimate, tuple(views))
        if step == max_steps:
            break
        yield Progress("measuring the offset", done, total * frames)  # a stop: no move
        for component, axis in stage_axes.items():
            here = stage.position(axis)
            stage.move_to(axis, here + signs[component] * move["xyz".index(component)])
    return AlignmentResult(False, log[-1]["distance_mm"], log, estimate, tuple(views))


POLL_S = 0.1  # how often a fit in progress lets the job be stopped (s)


def stage_moved(log: list[dict], stage, stage_axes: dict[str, str]) -> bool:
    """Whether an alignment that ended with `log` (`align`'s, as far as it got) moved the
    stage: a second measurement follows a move; with one, the stage stands elsewhere than
    at it (a stop before any move, or in the first measurement's fit, leaves it where it
    was). A stage that does not answer may have moved: True."""
    if not log:
        return False
    if len(log) > 1:
        return True
    try:
        return any(abs(stage.position(stage_axes[c]) - at) > 1e-6
                   for c, at in log[0]["stage_mm"].items())
    except Exception:  # DeviceError, or a controller gone half way: it may have moved
        return True


def _stoppable(compute, progress: Progress):
    """`compute()` (a fit: it touches no device) in a thread of its own, the job yielding
    `progress` every POLL_S meanwhile: a job stopped during it ends at once, the fit left
    to finish unseen; a job returning what it returns."""
    from concurrent.futures import ThreadPoolExecutor

    pool = ThreadPoolExecutor(1, thread_name_prefix="rotvis alignment fit")
    try:
        future = pool.submit(compute)
        while True:
            try:
                return future.result(timeout=POLL_S)
            except TimeoutError:
                yield progress
    finally:
        pool.shutdown(wait=False)
