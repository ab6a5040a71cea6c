"""Omnidirectional localization (seed 001, MATH.md section 5): where a target is, in the
main camera's frame at pan = tilt = 0, wherever the turntable had to turn to see it.

At readings (α, β) the camera has moved by M(α, β) = Rot(pan, α) ∘ Rot(tilt, β), so a
point seen at x_cam is at x_main = M(α, β) x_cam. All frames of one position see one
static target: its pose in main and each frame's reading errors (with the turntable's
reading noise as their prior) are fitted to every detected point of every frame, so
that the frames fuse into one estimate. The position is the centroid of the target's
grid points. Its uncertainty adds, to the fit's own (pixel noise and reading noise),
the calibrated axes' (each axis's direction and position spread evenly over the two
directions across it) and the camera's intrinsics' (focal length, principal point),
each carried through by refitting with it moved by its sigma.

Circle centres seen in perspective are biased (`core.geometry.circle_bias`): for circle grids
the fit is repeated with the detected centres corrected by the bias at the fitted pose,
and the size of the correction is reported per position.

Frames: main (mm); readings in degrees; pixels as OpenCV.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel
from core.geometry.circle_bias import ellipse_centre_bias_px
from core.geometry.kinematics import Axis, Pose, turntable_motion
from core.geometry.pnp import board_pose
from core.geometry.targets import Target
from core.procedures.noise import READING_NOISE_FLOOR_DEG, determined_share, noise_factor


@dataclass(frozen=True, eq=False)
class LocalizeView:
    """The main camera's detection of the target at one position, at readings (deg)."""

    image: str
    position: str
    pan_deg: float
    tilt_deg: float
    ids: np.ndarray
    points_px: np.ndarray


@dataclass(frozen=True, eq=False)
class CalibratedTurntable:
    """The axes in the main frame with their one-sigma (direction deg, position mm); no
    tilt axis for a single-axis turntable. `reading_noise_deg`: the readings' noise;
    `ranges_deg`: the readings the axes were calibrated over, per axis (min, max)."""

    pan: Axis
    tilt: Axis | None
    pan_std: tuple[float, float] = (0.0, 0.0)
    tilt_std: tuple[float, float] = (0.0, 0.0)
    reading_noise_deg: float = 0.0
    ranges_deg: dict[str, tuple[float, float]] = field(default_factory=dict)

    def motion(self, pan_deg: float, tilt_deg: float) -> Pose:
        """The camera in main at these readings: x_main = R x_camera + t."""
        if self.tilt is None:
            return self.pan.motion(pan_deg)
        return turntable_motion(self.pan, self.tilt, pan_deg, tilt_deg)

    def shifted(self, k: int, amount: float) -> CalibratedTurntable:
        """The axes with parameter k (0-3 pan, 4-7 tilt: direction across it, twice,
        rad; position across it, twice, mm) moved by `amount`."""
        axes = {"pan": self.pan, "tilt": self.tilt}
        name = "pan" if k < 4 else "tilt"
        change = np.zeros(4)
        change[k % 4] = amount
        return replace(self, **{name: axes[name].moved_across(change)})

    def parameter_std(self) -> np.ndarray:
        """The one-sigma of each of `shifted`'s parameters (rad or mm)."""
        stds = [self.pan_std] + ([self.tilt_std] if self.tilt is not None else [])
        out = []
        for direction_deg, position_mm in stds:
            out += [np.radians(direction_deg) / np.sqrt(2)] * 2 + [position_mm / np.sqrt(2)] * 2
        return np.array(out)


@dataclass(frozen=True, eq=False)
class Position:
    """One located position: the target's centroid in main (mm) with its covariance
    (3 x 3, mm^2) and what went into it."""

    name: str
    xyz_mm: np.ndarray
    covariance: np.ndarray
    frames: int
    rms_px: float
    target_in_main: Pose
    circle_bias_px: float = 0.0  # the largest correction of a dot's centre
    circle_bias_shift_mm: float = 0.0  # how far the correction moved the position
    images: list[str] = field(default_factory=list)

    @property
    def radial_std_mm(self) -> float:
        """The one-sigma of the position as a whole (mm): sqrt of the covariance's trace,
        the RMS length of the position's error in 3-D."""
        return float(np.sqrt(np.trace(self.covariance)))


def _fit_position(views: list[LocalizeView], camera: CameraModel, target: Target,
                  table: CalibratedTurntable, start: Pose,
                  corrections: list[np.ndarray] | None = None,
                  noise_px: float | None = None):
    """(target pose in main, covariance of its centroid (pixel and reading noise), RMS px,
    the pixel noise its pixels are weighed by): the frames of one position fitted
    together. Without `noise_px` the noise is estimated, by a first fit weighing the
    pixels at 0.1 px and a second at the noise the first one found; with it, the frames
    are fitted once, weighed by it (the refits of `_held_covariance`: the same weights
    as the fit they move from, in half the time)."""
    from scipy.optimize import least_squares

    objects = target.object_points()
    centre = objects.mean(axis=0)
    observed = [v.points_px - (corrections[k] if corrections else 0.0)
                for k, v in enumerate(views)]
    reading_noise = max(table.reading_noise_deg, READING_NOISE_FLOOR_DEG)

    def pixel_residuals(p):
        pose = start.perturbed(p[:6])
        out = []
        for k, v in enumerate(views):
            da, db = p[6 + 2 * k:8 + 2 * k]
            in_camera = pose.then(table.motion(v.pan_deg + da, v.tilt_deg + db).inverse())
            out.append((camera.project(in_camera.apply(objects[v.ids])) - observed[k]).ravel())
        return np.concatenate(out)

    def residuals(p, noise_px):
        return np.concatenate([pixel_residuals(p) / noise_px, p[6:] / reading_noise])

    p = np.zeros(6 + 2 * len(views))
    estimated = noise_px is None
    noise_px = 0.1 if estimated else noise_px
    for round_ in range(2 if estimated else 1):
        fit = least_squares(residuals, p, args=(noise_px,), method="lm", x_scale="jac")
        p = fit.x
        pixels = pixel_residuals(p)
        if round_ == 0 and estimated:  # the second pass at the pixel noise this one found
            try:
                inverse = np.linalg.inv(fit.jac.T @ fit.jac)
            except np.linalg.LinAlgError:
                raise DegenerateGeometry("the frames do not determine the target's pose"
                                         ) from None
            factor = noise_factor(float(pixels @ pixels) / noise_px**2, pixels.size,
                                  determined_share(inverse, fit.jac[:pixels.size]))
            noise_px = max(noise_px * factor, 1e-6)
    jac = fit.jac
    try:
        covariance = np.linalg.inv(jac.T @ jac)
    except np.linalg.LinAlgError:
        raise DegenerateGeometry("the frames do not determine the target's pose") from None
    pose = start.perturbed(p[:6])
    # the centroid R c + t moves by -[R c]x dr + dt for a change (dr, dt)
    arm = pose.R @ centre
    cross = np.array([[0, arm[2], -arm[1]], [-arm[2], 0, arm[0]], [arm[1], -arm[0], 0]])
    sensitivity = np.hstack([cross, np.eye(3)])
    centroid_covariance = sensitivity @ covariance[:6, :6] @ sensitivity.T
    return pose, centroid_covariance, float(np.sqrt(np.mean(pixels**2) * 2)), noise_px


def locate(name: str, views: list[LocalizeView], camera: CameraModel, target: Target,
           table: CalibratedTurntable, camera_spread: list[CameraModel] = ()) -> Position:
    """One position from all its frames, with its uncertainty; `camera_spread`: the
    camera moved by one sigma in each of its intrinsic unknowns
    (`core.calibration.cameras.CameraIntrinsics.spread`), whose uncertainty then enters too."""
    if not views:
        raise DegenerateGeometry(f"position {name}: no frame found the target")
    first = views[0]
    seen = board_pose(camera, target, first.ids, first.points_px)
    start = seen.then(table.motion(first.pan_deg, first.tilt_deg))
    pose, covariance, rms, noise_px = _fit_position(views, camera, target, table, start)
    bias_px = shift_mm = 0.0
    centre = target.object_points().mean(axis=0)
    if target.kind in ("circles", "acircles"):
        uncorrected = pose.apply(centre)
        corrections = []
        for v in views:
            in_camera = pose.then(table.motion(v.pan_deg, v.tilt_deg).inverse())
            corrections.append(ellipse_centre_bias_px(
                camera.camera_matrix, in_camera.R, in_camera.t,
                target.object_points()[v.ids, :2], target.dot_diameter_mm / 2))
        pose, covariance, rms, noise_px = _fit_position(views, camera, target, table, pose,
                                                        corrections)
        bias_px = float(max(np.abs(c).max() for c in corrections))
        shift_mm = float(np.linalg.norm(pose.apply(centre) - uncorrected))
    xyz = pose.apply(centre)
    variants = [(camera, table.shifted(k, std)) for k, std in
                enumerate(table.parameter_std()) if std > 0]
    variants += [(moved, table) for moved in camera_spread]
    covariance = covariance + _held_covariance(views, target, pose, xyz, variants, noise_px)
    return Position(name, xyz, covariance, len(views), rms, pose, bias_px, shift_mm,
                    [v.image for v in views])


def _held_covariance(views, target, pose, xyz, variants, noise_px: float) -> np.ndarray:
    """The position's covariance from unknowns the fit holds at their estimates (the axes,
    the camera's intrinsics): each variant (camera, turntable) is the calibration moved
    by one sigma in one of them, independent of the others; the frames are refitted with
    it, weighed by the fit's pixel noise `noise_px` (without the bias correction's small
    change)."""
    out = np.zeros((3, 3))
    for camera, table in variants:
        moved, *_ = _fit_position(views, camera, target, table, pose, noise_px=noise_px)
        change = moved.apply(target.object_points().mean(axis=0)) - xyz
        out += np.outer(change, change)
    return out
