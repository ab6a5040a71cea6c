"""Checks on the turntable sweeps before and after the axes are fitted (seed 001).

- `check_sweep`: a sweep must cover enough of the circle for a circle fit (and, with
  its own minimum, the offset's sweep of seed 000 for its fits).
- `consistent_corner_order`: a board whose corner numbering turned half round in some
  frames (a chessboard's detector may start from either end) is renumbered to agree
  with the rest of the sweep.
- `circle_rms_mm`: how far the board points, measured by PnP in each frame, lie from
  circles about a given axis: the fit's quality in mm, the same for every estimator.

Frames: the reference camera's (aux1), mm; readings in degrees.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel
from core.geometry.kinematics import Axis, Pose
from core.geometry.pnp import board_pose
from core.geometry.targets import Target

MIN_SWEEP_DEG = 20.0  # below this the circles' centres are guesses
ONE_ANGLE_DEG = 1e-6  # readings that span less than this are all at one angle


def sweep_coverage_deg(readings) -> float:
    """How much of the circle the readings span (deg, at most 360)."""
    readings = np.asarray(readings, float)
    return float(min(np.ptp(readings), 360.0)) if readings.size else 0.0


def check_sweep(what: str, readings, min_frames: int = 3,
                min_deg: float = MIN_SWEEP_DEG) -> None:
    """DegenerateGeometry, saying how much `what` (a sweep) covers, if it has fewer than
    `min_frames` frames or covers less than `min_deg` of the circle (deg; 0: any turn,
    the readings not all at one angle). The axes' circle fits need 3 frames over
    MIN_SWEEP_DEG; the offset's fits (`core.procedures.offset`) 2 frames at two angles."""
    covered = sweep_coverage_deg(readings)
    if len(readings) < min_frames or covered < max(min_deg, ONE_ANGLE_DEG):
        span = (f" ({min(readings):.1f} to {max(readings):.1f} deg)" if len(readings) else "")
        over = f"over at least {min_deg:g} deg" if min_deg > 0 else "at two angles or more"
        raise DegenerateGeometry(
            f"{what} covers {covered:.1f} deg of the circle in {len(readings)} "
            f"frame(s){span}: the axis fit needs {min_frames} frames or more {over}")


def half_turn_ids(target: Target) -> np.ndarray | None:
    """The renumbering that turns the board half round about its centre (id -> new id),
    or None when the target's numbering cannot turn over (each point is unique)."""
    if target.kind == "charuco":
        return None
    points = target.object_points()
    turned = points.copy()
    turned[:, :2] = 2 * points[:, :2].mean(axis=0) - points[:, :2]  # through the centre
    order = np.argmin(np.linalg.norm(points[:, None] - turned[None], axis=2), axis=0)
    if not np.allclose(points[order], turned, atol=1e-6 * target.spacing_mm):
        return None
    return order


def consistent_corner_order(views: list, models: dict[str, CameraModel],
                            rig: dict[str, Pose], target: Target) -> tuple[list, list[str]]:
    """The views with every board numbered the same way, and the images renumbered.

    Walks the views outwards in readings from the one nearest zero; each is compared
    with the nearest view already decided: the board's orientation in the reference
    frame may differ by about the change of readings, never by a half turn. Where more
    views turned over than not, the first view was the odd one and all are turned."""
    flip = half_turn_ids(target)
    if flip is None or len(views) < 2:
        return list(views), []
    half_turn = np.diag([-1.0, -1.0, 1.0])  # about the board's z, in the board frame
    rotation = [(board_pose(models[v.camera], target, v.ids, v.points_px).then(rig[v.camera])).R
                for v in views]
    readings = np.array([(v.pan_deg, v.tilt_deg) for v in views])
    order = np.argsort(np.abs(readings).sum(axis=1))
    turned = {int(order[0]): False}
    for k in order[1:]:
        nearest = min(turned, key=lambda j: np.abs(readings[j] - readings[k]).sum())
        known = rotation[nearest] @ (half_turn if turned[nearest] else np.eye(3))
        as_is = _angle_deg(rotation[k], known)
        over = _angle_deg(rotation[k] @ half_turn, known)
        turned[int(k)] = bool(over < as_is)
    if sum(turned.values()) > len(views) / 2:
        turned = {k: not t for k, t in turned.items()}
    out, renumbered = [], []
    for k, v in enumerate(views):
        if turned[k]:
            out.append(replace(v, ids=flip[v.ids]))
            renumbered.append(v.image)
        else:
            out.append(v)
    return out, renumbered


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip((np.trace(a.T @ b) - 1) / 2, -1.0, 1.0))))


def circle_rms_mm(points_by_frame: list[np.ndarray], axis: Axis) -> float:
    """RMS distance (mm) of each board point's positions (frames, points, 3) from the
    best circle about `axis` through them: its offset along the axis and its radius
    are the means of the point's own; the angle along the circle does not count."""
    stack = np.stack(points_by_frame) - axis.point_mm
    along = stack @ axis.direction
    radius = np.linalg.norm(stack - along[..., None] * axis.direction, axis=2)
    return float(np.sqrt(np.mean((along - along.mean(axis=0))**2
                                 + (radius - radius.mean(axis=0))**2)))
