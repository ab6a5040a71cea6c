"""The turntable's axes from auxiliary cameras watching a board on it (seed 001).

The board rides the tilt stage. While only pan turns (tilt at 0), every board point
moves on a circle about the pan axis; while only tilt turns (pan at 0), about the
tilt axis. Two estimators:
- `paper_axes` (seed 001's pipeline): PnP of the board in each frame, moved into the
  reference camera aux1; for each board point, a plane fit (PCA) of its positions
  gives the axis direction and a circle fit a point of the axis; the directions are
  averaged and a line is fitted through the circles' centres.
- `joint_axes`: both axes (direction and position), the board's pose on the turntable
  at zero readings, and each frame's reading errors (with a prior whose size it
  estimates), fitted to every detected corner of every frame in every camera; the
  uncertainties come from its covariance. The cameras' poses in aux1 are held fixed.

Frames: all in the reference camera (aux1), mm; the tilt axis is given at pan = 0.
At readings (α, β) the board has moved by M(α, β) = Rot(pan, α) ∘ Rot(tilt, β).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from core.camera import CameraModel
from core.circle_fit import fit_circle
from core.errors import DegenerateGeometry
from core.kinematics import Axis, Pose, miss_distance_mm, skew_angle_deg, turntable_motion
from core.pnp import board_pose
from core.targets import Target


@dataclass(frozen=True, eq=False)
class AxisView:
    """One camera's detection of the turntable's board at readings (pan, tilt) deg."""

    camera: str
    image: str
    shot: int  # frames of one shot were taken at one instant: the same true angles
    pan_deg: float
    tilt_deg: float
    ids: np.ndarray
    points_px: np.ndarray


@dataclass(frozen=True, eq=False)
class AxesEstimate:
    """Both axes in the reference camera's frame, with what an operator can act on."""

    method: str
    pan: Axis
    tilt: Axis
    pan_std: tuple[float, float] | None = None  # direction (deg), position (mm), one sigma
    tilt_std: tuple[float, float] | None = None
    rms_px: float | None = None
    reading_errors_deg: dict[str, tuple[float, float]] = field(default_factory=dict)
    board_in_reference: Pose | None = None  # at zero readings

    @property
    def skew_deg(self) -> float:
        return skew_angle_deg(self.pan, self.tilt)

    @property
    def miss_mm(self) -> float:
        return miss_distance_mm(self.pan, self.tilt)


def _board_points_in_reference(views, models, rig, target) -> list[np.ndarray]:
    """Each view's board points (N, 3) in the reference frame, by PnP."""
    out = []
    for v in views:
        in_camera = board_pose(models[v.camera], target, v.ids, v.points_px)
        out.append(in_camera.then(rig[v.camera]).apply(target.object_points()))
    return out


def _fit_one_axis(points_by_frame: list[np.ndarray], readings: np.ndarray) -> Axis:
    """Seed 001's fit of one axis from the board points' positions over a sweep."""
    if len(points_by_frame) < 3:
        raise DegenerateGeometry(f"{len(points_by_frame)} frames: a circle needs 3 or more")
    if np.ptp(readings) < 1e-6:
        raise DegenerateGeometry("all frames of the sweep are at one angle")
    stack = np.stack(points_by_frame)  # (frames, points, 3)
    order = np.argsort(readings)
    normals, centres = [], []
    for k in range(stack.shape[1]):
        circle = fit_circle(stack[:, k])
        normal = circle.normal
        arm = stack[order, k] - circle.centre  # step by step: a sweep may go all round
        swept = np.cross(arm[:-1], arm[1:]).sum(axis=0)
        normals.append(normal if swept @ normal > 0 else -normal)  # right-handed
        centres.append(circle.centre)
    direction = np.mean(normals, axis=0)
    direction /= np.linalg.norm(direction)
    return Axis(direction, np.mean(centres, axis=0))


def paper_axes(pan_views: list[AxisView], tilt_views: list[AxisView],
               models: dict[str, CameraModel], rig: dict[str, Pose], target: Target
               ) -> AxesEstimate:
    """Seed 001's pipeline: PnP into aux1, a PCA plane and a circle per board point.

    Each sweep uses the camera that sees the whole board in most of its frames (its
    points then move together from frame to frame)."""
    axes = []
    for name, sweep, reading in (("pan", pan_views, "pan_deg"), ("tilt", tilt_views,
                                                                 "tilt_deg")):
        cameras: dict[str, list[AxisView]] = {}
        for v in sweep:
            if len(v.ids) == target.point_count:
                cameras.setdefault(v.camera, []).append(v)
        if not cameras:
            raise DegenerateGeometry(f"no camera sees the whole board in the {name} sweep")
        chosen = max(cameras.values(), key=len)
        points = _board_points_in_reference(chosen, models, rig, target)
        axes.append(_fit_one_axis(points, np.array([getattr(v, reading) for v in chosen])))
    return AxesEstimate("seed 001", axes[0], axes[1])


@dataclass(frozen=True, eq=False)
class _AxesModel:
    """Unknowns around a start: the pan and tilt axes (direction and point, each moved in
    the plane perpendicular to the start's direction), the board's pose at zero readings
    (rotation vector and translation, applied to the start's), and each shot's pan and
    tilt reading errors (deg). Residuals: pixel errors over `noise_px`, reading errors
    over `reading_noise_deg`."""

    views: list[AxisView]
    models: dict[str, CameraModel]
    rig: dict[str, Pose]
    target: Target
    start: AxesEstimate
    shots: list[int]
    noise_px: float
    reading_noise_deg: float

    BASE = 14

    @staticmethod
    def _moved(axis: Axis, p: np.ndarray) -> Axis:
        n0 = axis.direction
        e1 = np.cross(n0, [1.0, 0, 0] if abs(n0[0]) < 0.9 else [0, 1.0, 0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n0, e1)
        n = n0 + p[0] * e1 + p[1] * e2
        return Axis(n / np.linalg.norm(n), axis.point_mm + p[2] * e1 + p[3] * e2)

    def unpack(self, p: np.ndarray):
        import cv2

        pan = self._moved(self.start.pan, p[0:4])
        tilt = self._moved(self.start.tilt, p[4:8])
        base = self.start.board_in_reference
        board = Pose(cv2.Rodrigues(p[8:11])[0] @ base.R, base.t + p[11:14])
        errors = p[self.BASE:].reshape(-1, 2)
        return pan, tilt, board, errors

    def pixel_residuals(self, p: np.ndarray) -> np.ndarray:
        import cv2

        pan, tilt, board, errors = self.unpack(p)
        index = {s: k for k, s in enumerate(self.shots)}
        out = []
        for v in self.views:
            da, db = errors[index[v.shot]]
            moved = board.then(turntable_motion(pan, tilt, v.pan_deg + da, v.tilt_deg + db))
            in_camera = moved.then(self.rig[v.camera].inverse())
            model = self.models[v.camera]
            uv, _ = cv2.projectPoints(self.target.object_points()[v.ids],
                                      cv2.Rodrigues(in_camera.R)[0], in_camera.t,
                                      model.camera_matrix, model.dist_coeffs)
            out.append((uv.reshape(-1, 2) - v.points_px).ravel())
        return np.concatenate(out)

    def residuals(self, p: np.ndarray) -> np.ndarray:
        return np.concatenate([self.pixel_residuals(p) / self.noise_px,
                               p[self.BASE:] / self.reading_noise_deg])

    def sparsity(self):
        from scipy.sparse import lil_matrix

        index = {s: k for k, s in enumerate(self.shots)}
        rows = np.cumsum([0] + [2 * len(v.ids) for v in self.views])
        size = self.BASE + 2 * len(self.shots)
        pattern = lil_matrix((rows[-1] + 2 * len(self.shots), size), dtype=int)
        for v, r0, r1 in zip(self.views, rows[:-1], rows[1:], strict=True):
            pattern[r0:r1, :self.BASE] = 1
            k = self.BASE + 2 * index[v.shot]
            pattern[r0:r1, k:k + 2] = 1
        for k in range(2 * len(self.shots)):
            pattern[rows[-1] + k, self.BASE + k] = 1
        return pattern


MIN_SHOTS_TO_ESTIMATE_READING_NOISE = 8
FIRST_READING_NOISE_DEG = 0.005


def joint_axes(views: list[AxisView], models: dict[str, CameraModel], rig: dict[str, Pose],
               target: Target, start: AxesEstimate) -> AxesEstimate:
    """Both axes fitted to every corner of every frame, from `start` (the paper's result)."""
    from scipy.optimize import least_squares

    shots = sorted({v.shot for v in views})
    nearest = min(views, key=lambda v: abs(v.pan_deg) + abs(v.tilt_deg))
    seen = board_pose(models[nearest.camera], target, nearest.ids, nearest.points_px)
    in_reference = seen.then(rig[nearest.camera])  # at the nearest readings: turn it back
    back = turntable_motion(start.pan, start.tilt, nearest.pan_deg, nearest.tilt_deg).inverse()
    start = AxesEstimate(start.method, start.pan, start.tilt,
                         board_in_reference=in_reference.then(back))
    p = np.zeros(_AxesModel.BASE + 2 * len(shots))
    noise_px, reading = 0.1, FIRST_READING_NOISE_DEG
    estimate = len(shots) >= MIN_SHOTS_TO_ESTIMATE_READING_NOISE
    for _ in range(4 if estimate else 2):
        model = _AxesModel(views, models, rig, target, start, shots, noise_px, reading)
        fit = least_squares(model.residuals, p, jac_sparsity=model.sparsity(), method="trf",
                            x_scale="jac")
        p = fit.x
        pixels = model.pixel_residuals(p)
        dof = pixels.size - _AxesModel.BASE
        noise_px = float(np.sqrt(pixels @ pixels / dof))
        jac = fit.jac.toarray()
        try:
            covariance = np.linalg.inv(jac.T @ jac)
        except np.linalg.LinAlgError:
            raise DegenerateGeometry("the sweeps do not determine the axes") from None
        if estimate:  # EM: squared errors plus their posterior variances
            errors = p[_AxesModel.BASE:]
            variance = np.diag(covariance)[_AxesModel.BASE:]
            reading = max(float(np.sqrt(np.mean(errors**2 + variance))), 1e-5)
    model = _AxesModel(views, models, rig, target, start, shots, noise_px, reading)
    pan, tilt, board, errors = model.unpack(p)
    return AxesEstimate("joint", pan, tilt, _axis_std(covariance, 0), _axis_std(covariance, 4),
                        float(np.sqrt(np.mean(pixels**2) * 2)),
                        {str(s): (float(a), float(b)) for s, (a, b) in zip(shots, errors,
                                                                           strict=True)},
                        board)


def _axis_std(covariance: np.ndarray, k: int) -> tuple[float, float]:
    """One-sigma of an axis's direction (deg, total) and position (mm, total)."""
    direction = np.degrees(np.sqrt(covariance[k, k] + covariance[k + 1, k + 1]))
    position = np.sqrt(covariance[k + 2, k + 2] + covariance[k + 3, k + 3])
    return float(direction), float(position)


def direction_error_deg(a: Axis, b: Axis) -> float:
    return float(np.degrees(np.arccos(np.clip(a.direction @ b.direction, -1.0, 1.0))))


def position_error_mm(found: Axis, truth: Axis) -> float:
    """How far the found axis passes from the true one, at the true axis's foot from the
    frame's origin (mm)."""
    return found.distance_to(truth.foot(np.zeros(3)))
