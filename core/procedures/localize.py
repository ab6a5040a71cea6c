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

from core.errors import DegenerateGeometry, InputError
from core.geometry.camera import CameraModel
from core.geometry.circle_bias import ellipse_centre_bias_px
from core.geometry.kinematics import Axis, Pose, turntable_motion, unit
from core.geometry.pnp import board_pose
from core.geometry.targets import Target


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
        """T_main_cam at these readings."""
        if self.tilt is None:
            return self.pan.motion(pan_deg)
        return turntable_motion(self.pan, self.tilt, pan_deg, tilt_deg)

    def shifted(self, k: int, amount: float) -> CalibratedTurntable:
        """The axes with parameter k (0-3 pan, 4-7 tilt: direction across it, twice,
        rad; position across it, twice, mm) moved by `amount`."""
        axes = {"pan": self.pan, "tilt": self.tilt}
        name = "pan" if k < 4 else "tilt"
        axis, j = axes[name], k % 4
        across = _across(axis.direction)[j % 2]
        if j < 2:
            moved = Axis(unit(axis.direction + amount * across), axis.point_mm)
        else:
            moved = Axis(axis.direction, axis.point_mm + amount * across)
        return replace(self, **{name: moved})

    def parameter_std(self) -> np.ndarray:
        """The one-sigma of each of `shifted`'s parameters (rad or mm)."""
        stds = [self.pan_std] + ([self.tilt_std] if self.tilt is not None else [])
        out = []
        for direction_deg, position_mm in stds:
            out += [np.radians(direction_deg) / np.sqrt(2)] * 2 + [position_mm / np.sqrt(2)] * 2
        return np.array(out)


def _across(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    e1 = unit(np.cross(direction, [1.0, 0, 0] if abs(direction[0]) < 0.9 else [0, 1.0, 0]))
    return e1, np.cross(direction, e1)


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
    def std_mm(self) -> float:
        """The one-sigma of the position as a whole: sqrt of the covariance's trace."""
        return float(np.sqrt(np.trace(self.covariance)))

    def section(self) -> dict:
        out = {"xyz": self.xyz_mm.tolist(), "std_mm": self.std_mm,
               "xyz_std_mm": np.sqrt(np.diag(self.covariance)).tolist(),
               "covariance_mm2": self.covariance.tolist(), "frames": self.frames,
               "rms_px": self.rms_px, "images": list(self.images)}
        if self.circle_bias_px:
            out.update(circle_bias_px=self.circle_bias_px,
                       circle_bias_shift_mm=self.circle_bias_shift_mm)
        return out


MIN_READING_NOISE_DEG = 1e-6


def _fit_position(views: list[LocalizeView], camera: CameraModel, target: Target,
                  table: CalibratedTurntable, start: Pose,
                  corrections: list[np.ndarray] | None = None):
    """(target pose in main, covariance of its centroid (pixel and reading noise), RMS px,
    pixel noise): the frames of one position fitted together."""
    from scipy.optimize import least_squares

    objects = target.object_points()
    centre = objects.mean(axis=0)
    observed = [v.points_px - (corrections[k] if corrections else 0.0)
                for k, v in enumerate(views)]
    reading_noise = max(table.reading_noise_deg, MIN_READING_NOISE_DEG)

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
    noise_px = 0.1
    for _ in range(2):  # the second pass with the pixel noise the first one found
        fit = least_squares(residuals, p, args=(noise_px,), method="lm", x_scale="jac")
        p = fit.x
        pixels = pixel_residuals(p)
        noise_px = float(np.sqrt(pixels @ pixels / max(pixels.size - 6, 1)))
        noise_px = max(noise_px, 1e-6)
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
    (`core.calibration.document.camera_model_spread`), whose uncertainty then enters too."""
    if not views:
        raise DegenerateGeometry(f"position {name}: no frame found the target")
    first = views[0]
    seen = board_pose(camera, target, first.ids, first.points_px)
    start = seen.then(table.motion(first.pan_deg, first.tilt_deg))
    pose, covariance, rms, _ = _fit_position(views, camera, target, table, start)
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
        pose, covariance, rms, _ = _fit_position(views, camera, target, table, pose,
                                                 corrections)
        bias_px = float(max(np.abs(c).max() for c in corrections))
        shift_mm = float(np.linalg.norm(pose.apply(centre) - uncorrected))
    xyz = pose.apply(centre)
    variants = [(camera, table.shifted(k, std)) for k, std in
                enumerate(table.parameter_std()) if std > 0]
    variants += [(moved, table) for moved in camera_spread]
    covariance = covariance + _held_covariance(views, target, pose, xyz, variants)
    return Position(name, xyz, covariance, len(views), rms, pose, bias_px, shift_mm,
                    [v.image for v in views])


def _held_covariance(views, target, pose, xyz, variants) -> np.ndarray:
    """The position's covariance from unknowns the fit holds at their estimates (the axes,
    the camera's intrinsics): each variant (camera, turntable) is the calibration moved
    by one sigma in one of them, independent of the others; the frames are refitted with
    it (without the bias correction's small change)."""
    out = np.zeros((3, 3))
    for camera, table in variants:
        moved, *_ = _fit_position(views, camera, target, table, pose)
        change = moved.apply(target.object_points().mean(axis=0)) - xyz
        out += np.outer(change, change)
    return out


def turntable_from_calibration(calibration: dict) -> CalibratedTurntable:
    """The axes in the main frame from calibration.yaml: its `turntable` section (two
    axes), else the pan axis that the offset step found (a single-axis turntable)."""
    table = calibration.get("turntable")
    if table and "pan" in table:
        if table.get("frame", "main") != "main":
            raise InputError(f"the turntable's axes are in frame {table.get('frame')}, not "
                             "in the main camera's: register the main camera (register "
                             "shots) so that they can be carried into it", "turntable")

        def axis(name):
            spec = table[name]
            return (Axis(spec["direction"], spec["point"]),
                    (spec.get("direction_std_deg", 0.0), spec.get("point_std_mm", 0.0)))

        pan, pan_std = axis("pan")
        tilt, tilt_std = axis("tilt") if "tilt" in table else (None, (0.0, 0.0))
        return CalibratedTurntable(pan, tilt, pan_std, tilt_std,
                                   float(table.get("reading_noise_deg") or 0.0),
                                   {k: tuple(v) for k, v in
                                    table.get("calibrated_range_deg", {}).items()})
    offset = calibration.get("offset", {})
    if "axis_in_camera" in offset:
        spec = offset["axis_in_camera"]
        return CalibratedTurntable(Axis(spec["direction"], spec["point"]), None,
                                   reading_noise_deg=float(offset.get("reading_noise_deg")
                                                           or 0.0))
    raise InputError("the calibration has no turntable axes (a turntable section, or the "
                     "offset step's pan axis): run the axes step first or give --calib")


POSITION_COLUMNS = ("position", "x_mm", "y_mm", "z_mm", "std_mm", "frames", "rms_px")
REFERENCE_COLUMNS = ("from", "to", "distance_mm")
COMPARISON_COLUMNS = ("from", "to", "reference_mm", "measured_mm", "error_mm", "std_mm")


def positions_csv(positions: dict[str, dict]) -> str:
    """The `localization.positions` sections as CSV, one row a position."""
    rows = [",".join(POSITION_COLUMNS)]
    for name, p in positions.items():
        x, y, z = p["xyz"]
        rows.append(f"{name},{x:.4f},{y:.4f},{z:.4f},{p['std_mm']:.4f},{p['frames']},"
                    f"{p['rms_px']:.4f}")
    return "\n".join(rows) + "\n"


def read_reference_distances(path) -> list[dict]:
    """Reference distances between named positions (a CSV with columns from, to,
    distance_mm, as a laser rangefinder gives them); InputError naming the line."""
    import csv

    from core.files import read_text

    text = read_text(path)
    reader = csv.DictReader(text.splitlines())
    missing = [c for c in REFERENCE_COLUMNS if c not in (reader.fieldnames or [])]
    if missing:
        raise InputError(f"the reference file needs the columns {', '.join(REFERENCE_COLUMNS)}"
                         f" (missing: {', '.join(missing)})", str(path))
    rows = []
    for line, row in enumerate(reader, start=2):
        try:
            distance = float(row["distance_mm"])
        except (TypeError, ValueError):
            raise InputError(f"distance_mm {row['distance_mm']!r} is not a number",
                             f"{path}:{line}") from None
        if not (row["from"] or "").strip() or not (row["to"] or "").strip():
            raise InputError("a row needs the names of both positions", f"{path}:{line}")
        rows.append({"from": row["from"].strip(), "to": row["to"].strip(),
                     "distance_mm": distance})
    if not rows:
        raise InputError("the reference file has no distances", str(path))
    return rows


def reference_comparison(positions: dict[str, dict], references: list[dict]) -> list[dict]:
    """Measured against reference distances between named positions (seed 001's Table
    2), from the `localization.positions` sections: each row {from, to, reference_mm,
    measured_mm, error_mm, std_mm}. The std treats the two positions as independent:
    the axes' part of their errors, which they share, is counted twice (conservative)."""
    unknown = sorted({name for r in references for name in (r["from"], r["to"])}
                     - set(positions))
    if unknown:
        raise InputError(f"position(s) {', '.join(unknown)} of the reference file were never "
                         f"measured (measured: {', '.join(sorted(positions)) or 'none'})")
    rows = []
    for r in references:
        a, b = positions[r["from"]], positions[r["to"]]
        gap = np.subtract(b["xyz"], a["xyz"])
        measured = float(np.linalg.norm(gap))
        along = gap / measured if measured > 0 else np.zeros(3)
        spread = np.add(a["covariance_mm2"], b["covariance_mm2"])
        rows.append({"from": r["from"], "to": r["to"], "reference_mm": r["distance_mm"],
                     "measured_mm": measured, "error_mm": measured - r["distance_mm"],
                     "std_mm": float(np.sqrt(along @ spread @ along))})
    return rows


def comparison_csv(rows: list[dict]) -> str:
    lines = [",".join(COMPARISON_COLUMNS)]
    lines += [f"{r['from']},{r['to']},{r['reference_mm']:.4f},{r['measured_mm']:.4f},"
              f"{r['error_mm']:.4f},{r['std_mm']:.4f}" for r in rows]
    return "\n".join(lines) + "\n"
