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

from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel
from core.geometry.circle_fit import fit_circles
from core.geometry.covariance import held_covariance, robust_covariance
from core.geometry.kinematics import (
    Axis,
    Pose,
    miss_distance_mm,
    skew_angle_deg,
    turntable_motion,
)
from core.geometry.pnp import board_pose
from core.geometry.rotations import left_jacobian, skew
from core.geometry.targets import Target
from core.procedures.axes_checks import check_sweep, circle_rms_mm
from core.procedures.checkpoints import Checkpoint, checked
from core.procedures.noise import (
    FIRST_NOISE_PX,
    NOISE_ROUNDS,
    SETTLED,
    ReadingNoise,
    determined_share,
    noise_factor,
)
from core.procedures.trust_region import SPARSE_STEP_TOLERANCES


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


@dataclass(frozen=True)
class ReadingError:
    """A shot's true angles minus its readings (deg), as the images measure them, each
    with its one-sigma uncertainty."""

    pan_deg: float
    tilt_deg: float
    pan_std_deg: float
    tilt_std_deg: float


@dataclass(frozen=True, eq=False)
class AxesEstimate:
    """Both axes in the reference camera's frame, with what an operator can act on."""

    method: str
    pan: Axis
    tilt: Axis
    pan_std: tuple[float, float] | None = None  # direction (deg), position (mm), one sigma
    tilt_std: tuple[float, float] | None = None
    rms_px: float | None = None
    reading_errors: dict[int, ReadingError] = field(default_factory=dict)  # by shot
    board_in_reference: Pose | None = None  # at zero readings
    view_rms: np.ndarray | None = None  # px, per view fitted
    disagreeing_views: dict[str, float] = field(default_factory=dict)  # image: RMS px
    reading_noise_deg: float | None = None  # the readings' noise the fit estimated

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
    stack = np.stack(points_by_frame)  # (frames, points, 3)
    order = np.argsort(readings)
    normals, centres = [], []
    for k, circle in enumerate(fit_circles(stack.transpose(1, 0, 2))):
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
        per_shot = {v.shot: getattr(v, reading) for v in sweep}
        check_sweep(f"the {name} sweep", list(per_shot.values()))
        cameras: dict[str, list[AxisView]] = {}
        for v in sweep:
            if len(v.ids) == target.point_count:
                cameras.setdefault(v.camera, []).append(v)
        if not cameras:
            raise DegenerateGeometry(f"no camera sees the whole board in the {name} sweep")
        camera, chosen = max(cameras.items(), key=lambda item: len(item[1]))
        readings = np.array([getattr(v, reading) for v in chosen])
        check_sweep(f"the part of the {name} sweep in which {camera} sees the whole board",
                    readings)
        points = _board_points_in_reference(chosen, models, rig, target)
        axes.append(_fit_one_axis(points, readings))
    return AxesEstimate("seed 001", axes[0], axes[1])


@dataclass(frozen=True, eq=False)
class _AxesModel:
    """Unknowns around a start: the pan and tilt axes (direction and point, each moved in
    the plane perpendicular to the start's direction), the board's pose at zero readings
    (a small change of the start's), a small change of each uncertain camera's pose in
    the reference (with its covariance as a prior), and each shot's pan and tilt reading
    errors (deg). Residuals: pixel errors over `noise_px`, the cameras' changes whitened
    by their covariances, reading errors over `reading_noise_deg`."""

    views: list[AxisView]
    models: dict[str, CameraModel]
    rig: dict[str, Pose]
    whiteners: dict[str, np.ndarray]  # camera: W with W.T @ W the inverse covariance
    target: Target
    start: AxesEstimate
    shots: list[int]
    noise_px: float
    reading_noise_deg: float

    BASE = 14

    @property
    def free_cameras(self) -> list[str]:
        return sorted(self.whiteners)

    @property
    def readings_at(self) -> int:
        return self.BASE + 6 * len(self.whiteners)

    def camera_change(self, p: np.ndarray, k: int) -> np.ndarray:
        """The change of the k-th free camera's pose (as `Pose.perturbed` takes it)."""
        return p[self.BASE + 6 * k:self.BASE + 6 * k + 6]

    def unpack(self, p: np.ndarray):
        pan = self.start.pan.moved_across(p[0:4])
        tilt = self.start.tilt.moved_across(p[4:8])
        board = self.start.board_in_reference.perturbed(p[8:14])
        cameras = dict(self.rig)
        for k, name in enumerate(self.free_cameras):
            cameras[name] = self.rig[name].perturbed(self.camera_change(p, k))
        errors = p[self.readings_at:].reshape(-1, 2)
        return pan, tilt, board, cameras, errors

    @cached_property
    def _layout(self) -> dict:
        """What stays fixed between evaluations: every view's points, stacked."""
        counts = [len(v.ids) for v in self.views]
        index = {s: k for k, s in enumerate(self.shots)}
        view_of_point = np.repeat(np.arange(len(self.views)), counts)
        cameras = np.array([v.camera for v in self.views])
        return {"view_of_point": view_of_point,
                "board_points": self.target.object_points()[np.concatenate(
                    [v.ids for v in self.views])],
                "observed": np.concatenate([v.points_px for v in self.views]),
                "shot_of_view": np.array([index[v.shot] for v in self.views]),
                "readings": np.array([(v.pan_deg, v.tilt_deg) for v in self.views]),
                "points_of_camera": {c: np.flatnonzero(cameras[view_of_point] == c)
                                     for c in sorted(set(cameras))},
                "cameras": cameras}

    def pixel_residuals(self, p: np.ndarray) -> np.ndarray:
        """Projected minus detected pixels of every point, view by view, (u, v) each:
        x_camera = camera_in_reference⁻¹ M(α + δα, β + δβ) board0_in_reference x_board,
        for all views at once (the fit evaluates this hundreds of times)."""
        pan, tilt, board, cameras, errors = self.unpack(p)
        layout = self._layout
        angles = np.radians(layout["readings"] + errors[layout["shot_of_view"]])
        tilt_r, tilt_t = _turns(tilt, angles[:, 1])
        pan_r, pan_t = _turns(pan, angles[:, 0])
        to_camera = np.stack([cameras[c].R.T for c in layout["cameras"]])
        camera_t = np.stack([cameras[c].t for c in layout["cameras"]])
        rotation = to_camera @ pan_r @ tilt_r @ board.R
        inner = np.einsum("vij,j->vi", tilt_r, board.t) + tilt_t
        shift = np.einsum("vij,vj->vi", pan_r, inner) + pan_t - camera_t
        translation = np.einsum("vij,vj->vi", to_camera, shift)
        k = layout["view_of_point"]
        in_camera = np.einsum("pij,pj->pi", rotation[k], layout["board_points"]) + translation[k]
        uv = np.empty((len(k), 2))
        for camera, points in layout["points_of_camera"].items():
            uv[points] = self.models[camera].project(in_camera[points])
        return (uv - layout["observed"]).ravel()

    def residuals(self, p: np.ndarray) -> np.ndarray:
        priors = [self.whiteners[name] @ self.camera_change(p, k)
                  for k, name in enumerate(self.free_cameras)]
        return np.concatenate([self.pixel_residuals(p) / self.noise_px, *priors,
                               p[self.readings_at:] / self.reading_noise_deg])

    def jacobian(self, p: np.ndarray):
        """d `residuals` / d p (scipy.sparse CSR), analytic: each point's projection
        derivative (OpenCV's) chained through the camera's pose, the pan turn, the tilt
        turn and the board's pose, the composition `pixel_residuals` evaluates, with the
        changes of p as `unpack` applies them (rotation vectors through SO(3)'s left
        Jacobian, an axis's direction through its normalization)."""
        from scipy import sparse

        pan, tilt, board, cameras, errors = self.unpack(p)
        layout = self._layout
        k = layout["view_of_point"]
        angles = np.radians(layout["readings"] + errors[layout["shot_of_view"]])  # (V, 2)
        tilt_r, _ = _turns(tilt, angles[:, 1])
        pan_r, _ = _turns(pan, angles[:, 0])
        placed = layout["board_points"] @ board.R.T + board.t  # at zero readings
        tilted = np.einsum("pij,pj->pi", tilt_r[k], placed - tilt.point_mm) + tilt.point_mm
        panned = np.einsum("pij,pj->pi", pan_r[k], tilted - pan.point_mm) + pan.point_mm
        rotation_of = {c: cameras[c].R for c in layout["points_of_camera"]}
        facing = np.empty((len(k), 2, 3))  # d uv / d panned, px/mm
        blocks = np.zeros((len(k), 2, self.readings_at + 2))  # shared, cameras, readings
        for camera, points in layout["points_of_camera"].items():
            r, t = rotation_of[camera], cameras[camera].t
            _, d_uv = self.models[camera].project_with_derivative((panned[points] - t) @ r)
            facing[points] = d_uv @ r.T
            if camera in self.whiteners:  # Seen: R^T (x - t), R = Rod(r) R0, t = t0 + d
                at = self.BASE + 6 * self.free_cameras.index(camera)
                turn = left_jacobian(self.camera_change(p, self.free_cameras.index(camera))[:3])
                blocks[points, :, at:at + 3] = d_uv @ r.T @ skew(panned[points] - t) @ turn
                blocks[points, :, at + 3:at + 6] = -d_uv @ r.T
        per_degree = np.pi / 180
        pan_columns, pan_reading = _turn_derivatives(
            self.start.pan, p[0:4], pan_r, angles[:, 0], k, tilted - pan.point_mm, pan)
        blocks[:, :, 0:4] = facing @ pan_columns
        blocks[:, :, -2] = np.einsum("pij,pj->pi", facing, pan_reading) * per_degree
        facing = facing @ pan_r[k]  # d uv / d tilted
        tilt_columns, tilt_reading = _turn_derivatives(
            self.start.tilt, p[4:8], tilt_r, angles[:, 1], k, placed - tilt.point_mm, tilt)
        blocks[:, :, 4:8] = facing @ tilt_columns
        blocks[:, :, -1] = np.einsum("pij,pj->pi", facing, tilt_reading) * per_degree
        facing = facing @ tilt_r[k]  # d uv / d placed
        blocks[:, :, 8:11] = -facing @ skew(placed - board.t) @ left_jacobian(p[8:11])
        blocks[:, :, 11:14] = facing
        blocks /= self.noise_px
        # the pixel rows' columns: the shared ones, the camera's if free, the shot's readings
        reading_column = self.readings_at + 2 * layout["shot_of_view"][k]
        columns = np.broadcast_to(np.arange(blocks.shape[2]), blocks.shape).copy()
        columns[:, :, -2:] = reading_column[:, None, None] + np.arange(2)
        used = np.ones(blocks.shape[2], bool)
        used[self.BASE:self.readings_at] = False
        kept = np.broadcast_to(used, blocks.shape).copy()
        for camera, points in layout["points_of_camera"].items():
            if camera in self.whiteners:
                at = self.BASE + 6 * self.free_cameras.index(camera)
                kept[points, :, at:at + 6] = True
        rows = np.broadcast_to(np.arange(2 * len(k)).reshape(-1, 2, 1), blocks.shape)
        row_parts, column_parts, value_parts = [rows[kept]], [columns[kept]], [blocks[kept]]
        row = 2 * len(k)
        for index, name in enumerate(self.free_cameras):  # the priors: W (change)
            at = self.BASE + 6 * index
            grid = np.mgrid[0:6, 0:6]
            row_parts.append((row + grid[0]).ravel())
            column_parts.append((at + grid[1]).ravel())
            value_parts.append(self.whiteners[name].ravel())
            row += 6
        readings = np.arange(2 * len(self.shots))
        row_parts.append(row + readings)
        column_parts.append(self.readings_at + readings)
        value_parts.append(np.full(readings.size, 1 / self.reading_noise_deg))
        shape = (row + readings.size, self.readings_at + readings.size)
        return sparse.csr_matrix((np.concatenate(value_parts), (np.concatenate(row_parts),
                                                                 np.concatenate(column_parts))),
                                 shape=shape)

    def clusters(self) -> np.ndarray:
        """Each residual's view (its errors shared with the view's other points), -1 for
        the priors' rows (see `core.geometry.covariance`)."""
        counts = [2 * len(v.ids) for v in self.views]
        priors = 6 * len(self.whiteners) + 2 * len(self.shots)
        return np.concatenate([np.repeat(np.arange(len(counts)), counts), -np.ones(priors, int)])

    def view_rms_px(self, p: np.ndarray) -> np.ndarray:
        """Each view's RMS reprojection error (px, per point)."""
        pixels = self.pixel_residuals(p)
        rows = np.cumsum([0] + [2 * len(v.ids) for v in self.views])
        return np.array([np.sqrt(np.mean(pixels[r0:r1]**2) * 2)
                         for r0, r1 in zip(rows[:-1], rows[1:], strict=True)])


DISAGREEING_VIEW_FACTOR = 3.0  # a view whose RMS exceeds this many times the median
MAX_LEFT_OUT = 0.1  # the share of views that may be left out as disagreeing


def joint_axes(views: list[AxisView], models: dict[str, CameraModel], rig: dict[str, Pose],
               target: Target, start: AxesEstimate,
               rig_covariance: dict[str, np.ndarray] | None = None,
               spreads: dict[str, list[CameraModel]] | None = None,
               checkpoint: Checkpoint | None = None,
               noise_rounds: int = NOISE_ROUNDS) -> AxesEstimate:
    """Both axes fitted to every corner of every frame, from `start` (the paper's result).

    `rig_covariance` (camera: 6 x 6, as `CameraPose.covariance`) lets those cameras'
    poses move within their uncertainty, so that it enters the axes'; `spreads` (as
    `core.procedures.rig.fit_poses` takes them) does the same for the intrinsics. Views that
    disagree with the rest (RMS over `DISAGREEING_VIEW_FACTOR` times the median) are
    left out one at a time, the worst first, and the fit repeated (at most a tenth of the
    views); they are listed in `disagreeing_views`. `checkpoint` is passed before every
    evaluation (`core.procedures.checkpoints`). The corner and reading noises that weigh
    the fit are estimated over up to `noise_rounds` fits, each weighed with the noises
    of the one before; one round weighs it with the first guesses, enough to start the
    joint adjustment, which estimates them again and whose figures replace these (on the
    twin's 194 rig-and-axes frames it saves three fits, 1.82 to 0.88 CPU s)."""
    disagreeing: dict[str, float] = {}
    while True:
        kept = [v for v in views if v.image not in disagreeing]
        fit = _fit_joint(kept, models, rig, target, start, rig_covariance or {}, spreads or {},
                         checkpoint, noise_rounds)
        worst = int(np.argmax(fit.view_rms))
        limit = DISAGREEING_VIEW_FACTOR * float(np.median(fit.view_rms))
        if fit.view_rms[worst] <= limit or len(disagreeing) >= MAX_LEFT_OUT * len(views):
            return replace(fit, disagreeing_views=disagreeing)
        disagreeing[kept[worst].image] = float(fit.view_rms[worst])  # worst first: it drags


def _fit_joint(views, models, rig, target, start, rig_covariance, spreads,
               checkpoint: Checkpoint | None, noise_rounds: int) -> AxesEstimate:
    from scipy.optimize import least_squares

    shots = sorted({v.shot for v in views})
    nearest = min(views, key=lambda v: abs(v.pan_deg) + abs(v.tilt_deg))
    seen = board_pose(models[nearest.camera], target, nearest.ids, nearest.points_px)
    in_reference = seen.then(rig[nearest.camera])  # at the nearest readings: turn it back
    back = turntable_motion(start.pan, start.tilt, nearest.pan_deg, nearest.tilt_deg).inverse()
    start = AxesEstimate(start.method, start.pan, start.tilt,
                         board_in_reference=in_reference.then(back))
    used = {v.camera for v in views}
    whiteners = {name: np.linalg.inv(np.linalg.cholesky(cov))
                 for name, cov in rig_covariance.items()
                 if name in used and np.all(np.linalg.eigvalsh(cov) > 0)}
    reading = ReadingNoise(len(shots))
    model = _AxesModel(views, models, rig, whiteners, target, start, shots, FIRST_NOISE_PX,
                       reading.value)
    p = np.zeros(model.readings_at + 2 * len(shots))
    for _ in range(noise_rounds):
        fit = least_squares(checked(model.residuals, checkpoint), p,
                            jac=checked(model.jacobian, checkpoint), method="trf",
                            x_scale="jac", tr_options=SPARSE_STEP_TOLERANCES)
        p = fit.x
        pixels = model.pixel_residuals(p)
        inverse = _inverse_information(fit.jac)
        by_pixels = determined_share(inverse, fit.jac[:pixels.size])
        noise_px = model.noise_px * noise_factor(float(pixels @ pixels) / model.noise_px**2,
                                                 pixels.size, by_pixels)
        reading.update(p[model.readings_at:], np.diag(inverse)[model.readings_at:])
        settled = reading.settled and abs(noise_px / model.noise_px - 1) < SETTLED
        fitted, model = model, replace(model, noise_px=noise_px,
                                       reading_noise_deg=reading.value)
        if settled:  # another round would move nothing that matters
            break
    covariance = robust_covariance(fit.jac, fit.fun, model.clusters())  # of the last round
    changes = [replace(fitted, models={**models, name: moved}).residuals(p) - fit.fun
               for name, variants in spreads.items() if name in used for moved in variants]
    if changes:  # the intrinsics' uncertainty, which the fit holds fixed
        covariance = covariance + held_covariance(fit.jac, changes)
    pan, tilt, board, _, errors = model.unpack(p)
    error_std = np.sqrt(np.diag(covariance)[model.readings_at:]).reshape(-1, 2)
    return AxesEstimate(
        "joint", pan, tilt, _axis_std(covariance, 0), _axis_std(covariance, 4),
        float(np.sqrt(np.mean(pixels**2) * 2)),
        {s: ReadingError(float(e[0]), float(e[1]), float(sd[0]), float(sd[1]))
         for s, e, sd in zip(shots, errors, error_std, strict=True)},
        board, model.view_rms_px(p), reading_noise_deg=reading.value)


def _inverse_information(jacobian) -> np.ndarray:
    """(J^T J)^-1 of the whitened fit (dense; J dense or scipy sparse)."""
    from scipy import sparse

    jac = sparse.csr_matrix(jacobian)
    try:
        return np.linalg.inv((jac.T @ jac).toarray())
    except np.linalg.LinAlgError:
        raise DegenerateGeometry("the data do not determine the fit (singular)") from None


def _axis_std(covariance: np.ndarray, k: int) -> tuple[float, float]:
    """One-sigma of an axis's direction (deg, total) and position (mm, total)."""
    direction = np.degrees(np.sqrt(covariance[k, k] + covariance[k + 1, k + 1]))
    position = np.sqrt(covariance[k + 2, k + 2] + covariance[k + 3, k + 3])
    return float(direction), float(position)


def carried_into(axis: Axis, std: tuple[float, float], frame_in_reference: Pose,
                 covariance: np.ndarray | None) -> tuple[Axis, tuple[float, float]]:
    """The axis written in another frame (frame_in_reference given, with its 6 x 6
    covariance as `CameraPose.covariance`), its one-sigma widened by that pose's: the
    pose's rotation turns the axis about the reference's origin, so a far axis moves
    with it. A pose of unknown uncertainty (None) widens nothing."""
    moved = axis.moved(frame_in_reference.inverse())
    if covariance is None:
        return moved, (float(std[0]), float(std[1]))
    n = moved.direction
    basis = np.stack(moved.across())
    foot = moved.foot(np.zeros(3))
    step = 1e-6
    jacobian = np.zeros((4, 6))
    for k in range(6):
        change = np.zeros(6)
        change[k] = step
        other = axis.moved(frame_in_reference.perturbed(change).inverse())
        jacobian[:2, k] = basis @ (other.direction - n) / step
        jacobian[2:, k] = basis @ (other.foot(foot) - foot) / step
    spread = jacobian @ covariance @ jacobian.T
    direction = np.hypot(std[0], np.degrees(np.sqrt(spread[0, 0] + spread[1, 1])))
    position = np.hypot(std[1], np.sqrt(spread[2, 2] + spread[3, 3]))
    return moved, (float(direction), float(position))


def sweep_rms_mm(views: list[AxisView], models: dict[str, CameraModel],
                 rig: dict[str, Pose], target: Target, axis: Axis) -> float:
    """How far the sweep's board points (PnP in each view) lie from circles about `axis`
    (mm; see `circle_rms_mm`)."""
    return circle_rms_mm(_board_points_in_reference(views, models, rig, target), axis)


def _turns(axis: Axis, angles_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`Axis.motion` for many angles at once: rotations (V, 3, 3), translations (V, 3)."""
    n = axis.direction
    cross = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    rotation = (np.eye(3) + np.sin(angles_rad)[:, None, None] * cross
                + (1 - np.cos(angles_rad))[:, None, None] * (cross @ cross))
    return rotation, axis.point_mm - rotation @ axis.point_mm


def _turn_derivatives(start: Axis, change: np.ndarray, rotations: np.ndarray,
                      angles_rad: np.ndarray, view_of_point: np.ndarray, arms: np.ndarray,
                      axis: Axis) -> tuple[np.ndarray, np.ndarray]:
    """For points turned about `axis` (= `start.moved_across(change)`) as their view is:
    x' = R (x - o) + o, R (V, 3, 3) by `angles_rad` (V,) per view, `arms` = x - o (P, 3)
    of the views `view_of_point` (P,). Returns d x' / d change (P, 3, 4) and
    d x' / d angle (P, 3, per rad)."""
    e1, e2 = start.across()
    unnormalized = start.direction + change[0] * e1 + change[1] * e2
    n = axis.direction
    normalizing = (np.eye(3) - np.outer(n, n)) / np.linalg.norm(unnormalized)  # d n / d n~
    turned = np.einsum("pij,pj->pi", rotations[view_of_point], arms)  # R (x - o)
    # the rotation vector w = angle n moves R v by -[R v]x J_l(w) dw, dw = angle dn
    spins = np.stack([left_jacobian(a * n) @ normalizing * a for a in angles_rad])
    towards = -skew(turned) @ spins[view_of_point]
    out = np.empty((len(arms), 3, 4))
    out[:, :, 0] = towards @ e1
    out[:, :, 1] = towards @ e2
    sideways = np.eye(3) - rotations[view_of_point]  # the point o
    out[:, :, 2] = sideways @ e1
    out[:, :, 3] = sideways @ e2
    return out, np.cross(n, turned)


def direction_error_deg(a: Axis, b: Axis) -> float:
    return float(np.degrees(np.arccos(np.clip(a.direction @ b.direction, -1.0, 1.0))))


def position_error_mm(found: Axis, truth: Axis) -> float:
    """How far the found axis passes from the true one, at the true axis's foot from the
    frame's origin (mm)."""
    return found.distance_to(truth.foot(np.zeros(3)))
