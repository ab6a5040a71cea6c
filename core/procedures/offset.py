"""Optical centre to pan axis (seed 000): distance, direction, the move, and the check.

The camera turns about the pan axis before a static board. Three estimators:
- `coordinate_transformation` (seed 000's ref. 20): PnP of the board in every frame
  gives the optical centre in the board's frame; the axis comes from the rotations
  between frames and from the first frame paired with each other one.
- `joint_fit`: one least-squares fit of every detected corner of every frame, with
  the board's pose, the axis direction and position and each frame's reading error
  as unknowns: the maximum-likelihood estimate, with its covariance. A constant
  offset of the readings is not observable (it turns the board's pose with it) and
  does not change the distance or the move; a scale error of the readings is barely
  observable over a sweep the board stays in view for (it trades with the distance).
- the closed form (core.procedures.offset_closed_form), on two frames.

Frames: the camera frame (OpenCV axes, mm). The axis, written in the camera's own
frame, is the same at every reading: the camera turns about it. The optical centre
is the camera frame's origin, so the move that puts it on the axis is the foot of
the perpendicular from the origin to the axis (FORMATS.md section 3).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel
from core.geometry.kinematics import Axis, Pose, rotation_about, unit
from core.geometry.pnp import board_pose
from core.geometry.targets import Target
from core.procedures.axes_checks import check_sweep
from core.procedures.noise import (
    FIRST_NOISE_PX,
    NOISE_ROUNDS,
    READING_NOISE_FLOOR_DEG,
    SETTLED,
    ReadingNoise,
    determined_share,
    noise_factor,
    redundancy,
)

MIN_FRAMES = 2  # a sweep shows the axis from two frames at two readings on (`check_sweep`)


@dataclass(frozen=True, eq=False)
class OffsetView:
    """One frame of the sweep: the turntable's reading (deg) and the detected corners."""

    image: str
    reading_deg: float
    ids: np.ndarray  # (N,) into the target's points
    points_px: np.ndarray  # (N, 2)


@dataclass(frozen=True, eq=False)
class OffsetEstimate:
    """The pan axis in the camera's frame and what follows from it."""

    method: str
    axis: Axis  # in the camera frame, mm
    distance_std_mm: float | None = None
    azimuth_std_deg: float | None = None
    rms_px: float | None = None
    per_view_rms_px: dict[str, float] = field(default_factory=dict)
    reading_noise_deg: float | None = None  # the readings' noise, as the fit took it
    reading_errors_deg: dict[str, float] = field(default_factory=dict)  # per frame
    per_pair_mm: dict[str, float] = field(default_factory=dict)  # the distance per frame pair

    @property
    def move_camera_mm(self) -> np.ndarray:
        """The optical centre's move onto the axis, in the camera frame (3,) mm."""
        return self.axis.foot(np.zeros(3))

    @property
    def distance_mm(self) -> float:
        return float(np.linalg.norm(self.move_camera_mm))

    @property
    def azimuth_deg(self) -> float:
        return azimuth_deg(self.axis)


def azimuth_deg(axis: Axis) -> float:
    """Seed 000's ω: the direction of the optical centre seen from the axis, in the plane
    perpendicular to it; atan2(c·x⊥, c·z⊥) with c = -move (FORMATS.md section 3)."""
    n = axis.direction
    x_perp, z_perp = (unit(v - (v @ n) * n) for v in (np.eye(3)[0], np.eye(3)[2]))
    c = -axis.foot(np.zeros(3))
    return float(np.degrees(np.arctan2(c @ x_perp, c @ z_perp)))


def move_world(estimate: OffsetEstimate) -> tuple[float, float]:
    """Seed 000's eq. 13: (ΔY_w, ΔZ_w) = (|l sin ω|, |l cos ω|), mm."""
    w = np.radians(estimate.azimuth_deg)
    return (float(abs(estimate.distance_mm * np.sin(w))),
            float(abs(estimate.distance_mm * np.cos(w))))


# --- the coordinate-transformation method -------------------------------------------------

def coordinate_transformation(camera: CameraModel, target: Target, views: list[OffsetView]
                              ) -> OffsetEstimate:
    """Seed 000's ref. 20: the camera's poses by PnP, moved into the board's frame; the
    axis direction from the rotations between them; then, as seed 000's Table 8 lists
    one distance per turn, the first frame against every other: the axis point that
    turns the one optical centre into the other by the readings' difference; their mean,
    weighted by the squared chord (short turns say little).

    The rotations give the direction far better than a plane through the centres: over
    ±12 deg at 50 mm the centres' arc rises 1 mm out of its chord, about PnP's own noise.
    """
    import cv2

    check_sweep("the offset sweep", [v.reading_deg for v in views], MIN_FRAMES, 0.0)
    poses = [board_pose(camera, target, v.ids, v.points_px) for v in views]
    centres = np.array([p.inverse().t for p in poses])  # optical centres in the board frame
    readings = np.array([v.reading_deg for v in views])
    middle = int(np.argmin(np.abs(readings - np.median(readings))))
    turn = np.zeros(3)
    for pose, reading in zip(poses, readings, strict=True):
        if reading != readings[middle]:  # R(n, Δα) = R_board_camk R_board_cam0^T
            relative = pose.R.T @ poses[middle].R
            turn += cv2.Rodrigues(relative)[0].ravel() * np.sign(reading - readings[middle])
    if np.linalg.norm(turn) < 1e-9:
        raise DegenerateGeometry("the frames show no turn of the camera")
    normal = unit(turn)  # right-handed with increasing readings
    # as seed 000's Table 8: the first frame against each other one, an axis point each
    first = int(np.argmin(readings))
    others = [k for k in range(len(views)) if readings[k] != readings[first]]
    points = [_axis_from_two(centres[[first, k]], normal, readings[[first, k]]).point_mm
              for k in others]
    # a pair's axis point is as uncertain as its chord is short: weight by chord squared
    weights = np.sin(np.radians(readings[others] - readings[first]) / 2) ** 2
    axis_board = Axis(normal, np.average(points, axis=0, weights=weights))
    # the same line in each camera's frame; average them (identical without noise)
    in_camera = [axis_board.moved(p) for p in poses]
    direction = unit(np.mean([a.direction for a in in_camera], axis=0))
    point = np.mean([a.foot(np.zeros(3)) for a in in_camera], axis=0)
    per_pair = {views[k].image: Axis(normal, q).distance_to(centres[first])
                for k, q in zip(others, points, strict=True)}
    return OffsetEstimate("coordinate transformation", Axis(direction, point),
                          per_pair_mm=per_pair)


def _axis_from_two(centres: np.ndarray, normal: np.ndarray, readings: np.ndarray) -> Axis:
    """The axis through two optical centres turned by the readings' difference about
    `normal`: on the chord's perpendicular bisector, at the distance the angle sets."""
    chord = centres[1] - centres[0]
    chord -= (chord @ normal) * normal
    turn = np.radians(readings[1] - readings[0])
    towards = unit(np.cross(normal, chord))
    middle = (centres[0] + centres[1]) / 2
    return Axis(normal, middle + towards * np.linalg.norm(chord) / 2 / np.tan(turn / 2))


# --- the joint fit --------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class _Model:
    """The joint fit's unknowns around a start: the board's pose (rotation vector, t) at
    reading 0; the axis direction and point, each moved in the plane perpendicular to the
    start's direction (the point's slide along the axis is no unknown); and each frame's
    reading error (deg). Residuals are normalized:
    pixel errors over the corner noise `noise_px`, reading errors over `reading_noise_deg`
    (their prior), so that the fit is the maximum-likelihood one for both."""

    camera: CameraModel
    target: Target
    views: list[OffsetView]
    start: Axis
    noise_px: float
    reading_noise_deg: float

    base = 10  # unknowns before the reading errors

    def unpack(self, p: np.ndarray) -> tuple[Pose, Axis, np.ndarray]:
        import cv2

        board = Pose(cv2.Rodrigues(p[:3])[0], p[3:6])
        return board, self.start.moved_across(p[6:10]), p[self.base:]

    def pixel_residuals(self, p: np.ndarray) -> np.ndarray:
        """Projected minus detected corners, px, frame after frame: in frame k the board's
        points at reading 0 turned back by Rot(n, o, reading_k + error_k)^-1, i.e.
        R_k^T (x - o) + o, every frame's at once (one projection for the sweep: a loop
        over the frames made the fit's Jacobian, 11 evaluations, most of its time)."""
        board, axis, errors = self.unpack(p)
        turns = rotation_about(axis.direction, np.radians(self._readings_deg + errors))
        around = self._corners_mm @ board.R.T + board.t - axis.point_mm
        in_camera = np.einsum("nj,nji->ni", around, turns[self._frame_of_corner])
        return (self.camera.project(in_camera + axis.point_mm) - self._detected_px).ravel()

    @cached_property
    def _readings_deg(self) -> np.ndarray:
        return np.array([v.reading_deg for v in self.views], float)

    @cached_property
    def _corners_mm(self) -> np.ndarray:
        """The board points (N, 3) mm of every frame's corners, frame after frame."""
        points = self.target.object_points()
        return np.concatenate([points[v.ids] for v in self.views])

    @cached_property
    def _frame_of_corner(self) -> np.ndarray:
        return np.concatenate([np.full(len(v.ids), k) for k, v in enumerate(self.views)])

    @cached_property
    def _detected_px(self) -> np.ndarray:
        return np.concatenate([v.points_px for v in self.views])

    def residuals(self, p: np.ndarray) -> np.ndarray:
        return np.concatenate([self.pixel_residuals(p) / self.noise_px,
                               p[self.base:] / self.reading_noise_deg])

    def jacobian(self, p: np.ndarray):
        """d residuals / d p (scipy sparse), by forward differences in as few evaluations
        as its sparsity allows: the board's pose and the axis reach every pixel residual
        (one evaluation each), but a frame's reading error only its frame's residuals and
        its own prior, so that all of them are stepped at once. A dense Jacobian of one
        evaluation per unknown made the fit grow as the cube of the frames (400 frames:
        460 s and 1.8 GB)."""
        from scipy import sparse

        at = self.residuals(p)
        columns = []
        for i in range(self.base):
            q = p.copy()
            q[i] += _step(p[i])
            columns.append((self.residuals(q) - at) / _step(p[i]))
        steps = np.array([_step(x) for x in p[self.base:]])
        q = p.copy()
        q[self.base:] += steps
        moved = self.residuals(q) - at
        counts = np.cumsum([0] + [2 * len(v.ids) for v in self.views])
        rows = [np.append(np.arange(a, b), counts[-1] + k)
                for k, (a, b) in enumerate(zip(counts[:-1], counts[1:], strict=True))]
        frame = np.concatenate([np.full(len(r), k) for k, r in enumerate(rows)])
        rows = np.concatenate(rows)
        readings = sparse.csr_matrix((moved[rows] / steps[frame], (rows, frame)),
                                     shape=(at.size, len(self.views)))
        return sparse.hstack([sparse.csr_matrix(np.column_stack(columns)), readings],
                             format="csr")


def joint_fit(camera: CameraModel, target: Target, views: list[OffsetView],
              start: OffsetEstimate | None = None,
              reading_noise_deg: float | None = None) -> OffsetEstimate:
    """The maximum-likelihood axis from all corners of all frames, with its covariance.

    The readings carry noise: each frame's reading error is an unknown with a Gaussian
    prior of `reading_noise_deg`; None estimates that noise from the data
    (`core.procedures.noise.ReadingNoise`: from the frames' fitted reading errors, from
    SHOTS_TO_ESTIMATE_READING_NOISE frames on; fewer keep FIRST_READING_NOISE_DEG, so that
    a small sweep is not overconfident). The corner noise is estimated from the pixel
    residuals, both as variance components, fit after fit until they settle.
    Without this, a turntable's 0.003 deg of noise shifts a board at 850 mm by 0.09 px,
    frame by frame, and a fit that ignores it reports a distance four times too certain.
    """
    import cv2
    from scipy.optimize import least_squares

    check_sweep("the offset sweep", [v.reading_deg for v in views], MIN_FRAMES, 0.0)
    start = start or coordinate_transformation(camera, target, views)
    nearest = min(views, key=lambda v: abs(v.reading_deg))
    board_k = board_pose(camera, target, nearest.ids, nearest.points_px)
    board0 = board_k.then(start.axis.motion(nearest.reading_deg))  # x_cam0 = Rot(α) x_camk
    p = np.concatenate([cv2.Rodrigues(board0.R)[0].ravel(), board0.t, np.zeros(4),
                        np.zeros(len(views))])
    noise_px = FIRST_NOISE_PX
    reading = ReadingNoise(len(views), reading_noise_deg)
    for _ in range(NOISE_ROUNDS):
        model = _Model(camera, target, views, start.axis, noise_px, reading.value)
        fit = least_squares(model.residuals, p, jac=model.jacobian, method="trf",
                            x_scale="jac", tr_solver="lsmr")
        p = fit.x
        pixels = model.pixel_residuals(p)
        inverse = _covariance(fit.jac, 1.0)
        by_pixels = determined_share(inverse, fit.jac[:pixels.size])
        if redundancy(pixels.size, by_pixels) <= 0:
            raise DegenerateGeometry("too few corners for the joint fit")
        new_px = noise_px * noise_factor(float(pixels @ pixels) / noise_px**2, pixels.size,
                                         by_pixels)
        reading.update(p[model.base:], np.diag(inverse)[model.base:])
        settled = reading.settled and abs(new_px / noise_px - 1) < SETTLED
        noise_px = new_px
        if settled:
            break
    model = _Model(camera, target, views, start.axis, noise_px, reading.value)
    covariance = _covariance(model.jacobian(p), 1.0)
    _, axis, errors = model.unpack(p)
    distance_std, azimuth_std = _derived_std(model, p, covariance)
    counts = np.cumsum([0] + [2 * len(v.ids) for v in views])
    per_view = {v.image: float(np.sqrt(np.mean(pixels[a:b] ** 2) * 2))
                for v, a, b in zip(views, counts[:-1], counts[1:], strict=True)}
    return OffsetEstimate("joint", axis, distance_std, azimuth_std,
                          float(np.sqrt(np.mean(pixels**2) * 2)), per_view,
                          reading_noise_deg=model.reading_noise_deg,
                          reading_errors_deg={v.image: float(e) for v, e in
                                              zip(views, errors, strict=True)})


def _covariance(jacobian, sigma2: float) -> np.ndarray:
    """sigma2 (J^T J)^-1 of a dense or scipy sparse Jacobian J."""
    information = jacobian.T @ jacobian
    information = information.toarray() if hasattr(information, "toarray") else information
    try:
        return sigma2 * np.linalg.inv(information)
    except np.linalg.LinAlgError:
        raise DegenerateGeometry("the sweep does not determine the axis (singular fit)") from None


def _derived_std(model: _Model, p: np.ndarray, covariance: np.ndarray) -> tuple[float, float]:
    """One-sigma of the distance (mm) and the azimuth (deg), by linear propagation."""
    def derived(q):
        axis = model.unpack(q)[1]
        return np.array([np.linalg.norm(axis.foot(np.zeros(3))), azimuth_deg(axis)])

    gradient = _numeric_jacobian(derived, p)
    variance = np.einsum("ij,jk,ik->i", gradient, covariance, gradient)
    return float(np.sqrt(variance[0])), float(np.sqrt(variance[1]))


def cramer_rao_distance_std(camera: CameraModel, target: Target, axis: Axis, board0: Pose,
                            readings_deg: np.ndarray, noise_px: float,
                            reading_noise_deg: float = 0.0) -> float:
    """The Cramér–Rao bound (mm, one sigma) on the distance for a sweep: the joint fit's
    covariance at the truth, with Gaussian corner noise and reading noise."""
    import cv2

    ids = np.arange(target.point_count)
    views = []
    for reading in readings_deg:
        in_camera = board0.then(axis.motion(reading).inverse())
        views.append(OffsetView(f"{reading}", float(reading), ids,
                                camera.project(in_camera.apply(target.object_points()))))
    model = _Model(camera, target, views, axis, noise_px,
                   max(reading_noise_deg, READING_NOISE_FLOOR_DEG))
    p = np.concatenate([cv2.Rodrigues(board0.R)[0].ravel(), board0.t, np.zeros(4),
                        np.zeros(len(views))])
    covariance = _covariance(model.jacobian(p), 1.0)
    return _derived_std(model, p, covariance)[0]


def _step(value: float) -> float:
    """The forward-difference step of an unknown at `value`."""
    return 1e-6 * max(1.0, abs(value))


def _numeric_jacobian(function, p: np.ndarray) -> np.ndarray:
    base = function(p)
    columns = []
    for i in range(p.size):
        q = p.copy()
        q[i] += _step(p[i])
        columns.append((function(q) - base) / _step(p[i]))
    return np.column_stack(columns)


# --- the check after the move ---------------------------------------------------------------

def verification(camera: CameraModel, target: Target, views: list[OffsetView],
                 axis_direction: np.ndarray | None = None) -> Verification:
    """The check after the move, from a new sweep.

    Seed 000's (its Table 11): the optical centre of every frame by PnP, in the board's
    frame, and their standard deviation about the centroid per axis (mm); PnP's own
    noise (0.1 to 0.4 mm at 850 mm) dominates it. With three frames or more and the
    axis direction known from the measurement, also the joint fit of the new sweep,
    started on the axis through the optical centre: the remaining distance with its
    uncertainty, which is the figure to judge the alignment by.
    """
    if len(views) < 2:
        raise DegenerateGeometry(f"{len(views)} verification frame(s): at least 2 are needed")
    centres = np.array([board_pose(camera, target, v.ids, v.points_px).inverse().t
                        for v in views])
    centroid = centres.mean(axis=0)
    remaining = None
    if axis_direction is not None and len(views) >= 3:
        start = OffsetEstimate("start", Axis(axis_direction, np.zeros(3)))
        remaining = joint_fit(camera, target, views, start=start)
    return Verification(len(views), centroid, centres.std(axis=0, ddof=1),
                        float(np.linalg.norm(centres - centroid, axis=1).max()), remaining)


@dataclass(frozen=True, eq=False)
class Verification:
    """The check after the move: the frames, the optical centres' centroid in the board's
    frame and their spread per axis (one sigma), the farthest from the centroid (mm), and
    the joint fit of the new sweep (the distance still left) when it could be made."""

    frames: int
    centroid_mm: np.ndarray
    xyz_std_mm: np.ndarray  # one sigma along the board frame's x, y, z
    max_from_centroid_mm: float
    remaining: OffsetEstimate | None
