"""Camera intrinsics by Zhang's method, with uncertainties and outlier rejection.

`calibrate_intrinsics` takes the detections of one camera's views of a target and
returns an `IntrinsicsResult`: the camera model, the RMS and per-view reprojection
errors (px), the one-sigma standard deviation of every parameter (from OpenCV's
`calibrateCameraExtended`, scaled by the residual), the views rejected as outliers
with their errors, and a coverage map of where in the image the points fell.

Outliers are removed one at a time, worst first, while a view's RMS exceeds both
`reject_factor` times the median view RMS and `reject_floor_px`; one bad view
inflates every other view's error, so it is never judged by a single pass.

OpenCV's solver weighs every point alike. A corner that the detector found less well
than its view's clean corners (`Detection.sigma_scale` over POOR_POINT_SCALE: glare,
a code dot, a blurred or cut square) is left out of this fit on its own, rather than
given full weight or losing its view: at a scale s it would carry 1/s^2 of a clean
corner's weight in a weighted fit, so little is lost, and the joint adjustment, which
has per-point weights, takes it back weighed.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace

import numpy as np

from core.detection.images import Detection
from core.detection.refinement import POOR_POINT_SCALE
from core.errors import DegenerateGeometry
from core.geometry.camera import CameraModel
from core.geometry.targets import Target
from core.messages import say

# distortion model -> coefficients: standard k1 k2 p1 p2 k3; radtan k1 k2 p1 p2 (k3 held
# at 0: what Kalibr's radtan holds); rational k1 k2 p1 p2 k3 k4 k5 k6
MODELS = {"standard": 5, "radtan": 4, "rational": 8}
LEAST_POINTS_KEPT = 6  # a view keeps all its points rather than fewer than this many
DIST_NAMES = ("k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6")


@dataclass(frozen=True)
class IntrinsicsOptions:
    model: str = "standard"
    fix_principal_point: bool = False
    fix_aspect_ratio: bool = False
    reject_outliers: bool = True
    reject_factor: float = 3.0
    reject_floor_px: float = 0.3
    coverage_grid: tuple[int, int] = (8, 6)  # cells across, down
    left_out: tuple[str, ...] = ()  # images the operator chose to leave out

    @property
    def parameter_count(self) -> int:
        focal = 1 if self.fix_aspect_ratio else 2
        return focal + (0 if self.fix_principal_point else 2) + MODELS[self.model]


@dataclass(frozen=True, eq=False)
class Coverage:
    """Points per cell of a grid over the image; rows top to bottom."""

    grid: tuple[int, int]
    counts: np.ndarray  # (rows, cols) int

    @property
    def covered_fraction(self) -> float:
        return float(np.count_nonzero(self.counts)) / self.counts.size

    def text(self) -> list[str]:
        """One string per row: '#' for a cell with points, '.' for an empty one."""
        return ["".join("#" if c else "." for c in row) for row in self.counts]


@dataclass(frozen=True, eq=False)
class IntrinsicsResult:
    camera: CameraModel
    options: IntrinsicsOptions
    rms_px: float
    per_view_rms_px: dict[str, float]
    rejected_views: dict[str, float]  # image -> its RMS when it was rejected
    camera_matrix_std_px: dict[str, float]  # fx, fy, cx, cy
    dist_coeffs_std: np.ndarray
    coverage: Coverage
    warnings: list[str] = field(default_factory=list)

    @property
    def views_used(self) -> int:
        return len(self.per_view_rms_px)


def calibrate_intrinsics(detections: list[tuple[Detection, Target]],
                         options: IntrinsicsOptions = IntrinsicsOptions(),
                         camera_name: str = "camera") -> IntrinsicsResult:
    """Zhang's calibration of one camera from its found detections (others are skipped)."""
    import cv2

    warnings: list[str] = []
    views = [(d, t) for d, t in detections if d.found and d.image not in options.left_out]
    if not views:
        raise DegenerateGeometry("the target was found in none of the images",
                                 f"camera {camera_name}")
    trusted = [_trusted_points(d) for d, _ in views]
    poor = [(len(d.ids) - len(k.ids)) for (d, _), k in zip(views, trusted, strict=True)]
    if sum(poor):
        warnings.append(say("{count} corner(s) in {views} view(s) found less well than "
                            "their view's others (glare, a code dot, blur?) are left out "
                            "of the intrinsics fit, their views kept", count=sum(poor),
                            views=sum(1 for n in poor if n)))
    views = [(k, t) for k, (_, t) in zip(trusted, views, strict=True)]
    sizes = Counter(d.image_size for d, _ in views)
    image_size = sizes.most_common(1)[0][0]
    if len(sizes) > 1:
        for d, _ in views:
            if d.image_size != image_size:
                warnings.append(say("{image}: image size {size} differs from the camera's "
                                    "{expected}; view left out", image=d.image,
                                    size="x".join(map(str, d.image_size)),
                                    expected="x".join(map(str, image_size))))
        views = [(d, t) for d, t in views if d.image_size == image_size]
    _check_enough(views, options, camera_name)

    flags = {"standard": 0, "radtan": cv2.CALIB_FIX_K3,
             "rational": cv2.CALIB_RATIONAL_MODEL}[options.model]
    if options.fix_principal_point:
        flags |= cv2.CALIB_FIX_PRINCIPAL_POINT
    if options.fix_aspect_ratio:
        flags |= cv2.CALIB_FIX_ASPECT_RATIO
    rejected: dict[str, float] = {}
    solution = _first_solution(views, image_size, flags, options)
    while True:
        per_view = solution["per_view"]
        if not options.reject_outliers:
            break
        median = float(np.median(per_view))
        worst = int(np.argmax(per_view))
        limit = max(options.reject_factor * median, options.reject_floor_px)
        if per_view[worst] <= limit or len(views) - 1 < _minimum_views(options):
            break
        rejected[views[worst][0].image] = float(per_view[worst])
        views = views[:worst] + views[worst + 1:]
        solution = _solve(views, image_size, flags, solution)

    k, d, std = solution["camera_matrix"], solution["dist_coeffs"], solution["std"]
    n_dist = MODELS[options.model]
    camera = CameraModel(k, d.ravel()[:n_dist], image_size)
    return IntrinsicsResult(
        camera=camera,
        options=options,
        rms_px=solution["rms"],
        per_view_rms_px={v.image: float(e) for (v, _), e in zip(views, per_view, strict=True)},
        rejected_views=rejected,
        camera_matrix_std_px=dict(zip(("fx", "fy", "cx", "cy"), map(float, std[:4]),
                                      strict=True)),
        dist_coeffs_std=std[4:4 + n_dist],
        coverage=coverage([v.points_px for v, _ in views], image_size, options.coverage_grid),
        warnings=warnings,
    )


def _trusted_points(detection: Detection) -> Detection:
    """`detection` without its points of a sigma scale over POOR_POINT_SCALE, unless
    fewer than LEAST_POINTS_KEPT would be left (then whole: the outlier rejection
    judges the view)."""
    keep = detection.point_sigma_scale() <= POOR_POINT_SCALE
    if keep.all() or np.count_nonzero(keep) < LEAST_POINTS_KEPT:
        return detection
    return replace(detection, points_px=detection.points_px[keep], ids=detection.ids[keep],
                   sigma_scale=detection.point_sigma_scale()[keep])


def _minimum_views(options: IntrinsicsOptions) -> int:
    """Zhang's method needs 3 views for focal lengths and principal point, 2 with the
    principal point fixed; the rational model's extra terms want one more."""
    views = 2 if options.fix_principal_point else 3
    return views + (1 if options.model == "rational" else 0)


def _check_enough(views, options: IntrinsicsOptions, camera_name: str) -> None:
    needed = _minimum_views(options)
    points = sum(len(d.ids) for d, _ in views)
    coordinates, unknowns = 2 * points, options.parameter_count + 6 * len(views)
    if len(views) < needed or coordinates < 2 * unknowns:
        raise DegenerateGeometry(
            say("{views} usable view(s) with {points} points: the {model} model needs at "
                "least {needed} views and twice as many coordinates as unknowns",
                views=len(views), points=points, model=options.model, needed=needed),
            f"camera {camera_name}")


POOR_FIT_PX = 1.0  # an RMS above this suggests OpenCV's start was too far from the truth
FOCAL_STARTS = (0.25, 0.4, 0.6, 1.0, 1.6)  # focal length guesses, times the image's long side


def _first_solution(views, image_size, flags: int, options: IntrinsicsOptions) -> dict:
    """Solve from OpenCV's own start (homographies); if the fit is poor, or the model is
    rational (wide-angle lenses, whose distortion the start ignores), also from several
    focal-length guesses, and keep the best. Seen on a fisheye set: 3.7 px from OpenCV's
    start, 0.49 px from a guess."""
    best = _solve(views, image_size, flags)
    if best["rms"] <= POOR_FIT_PX and options.model != "rational":
        return best
    width, height = image_size
    for factor in FOCAL_STARTS:
        f = factor * max(width, height)
        start = {"camera_matrix": np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1]]),
                 "dist_coeffs": np.zeros(MODELS[options.model])}
        try:
            candidate = _solve(views, image_size, flags, start)
        except DegenerateGeometry:
            continue
        if candidate["rms"] < best["rms"]:
            best = candidate
    return best


def _solve(views, image_size: tuple[int, int], flags: int, start: dict | None = None) -> dict:
    """One Levenberg-Marquardt solve, from OpenCV's start or from `start` (a solution)."""
    import cv2

    object_points = [t.object_points()[d.ids].astype(np.float32) for d, t in views]
    image_points = [d.points_px.astype(np.float32).reshape(-1, 1, 2) for d, _ in views]
    if start is None:
        guess, dist = np.eye(3), None  # with FIX_ASPECT_RATIO, fx/fy keeps the guess's ratio 1
    else:
        guess, dist = start["camera_matrix"].copy(), start["dist_coeffs"].copy()
        flags |= cv2.CALIB_USE_INTRINSIC_GUESS
    criteria = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 200, 1e-12)
    try:
        rms, k, d, _, _, std, _, per_view = cv2.calibrateCameraExtended(
            object_points, image_points, image_size, guess, dist, flags=flags,
            criteria=criteria)
    except cv2.error as exc:
        raise DegenerateGeometry(f"OpenCV could not calibrate these views ({exc.err})") from None
    return {"rms": float(rms), "camera_matrix": k, "dist_coeffs": d,
            "std": std.ravel(), "per_view": per_view.ravel()}


def coverage(views_px: list[np.ndarray], image_size: tuple[int, int],
             grid: tuple[int, int]) -> Coverage:
    """How many of the views' points (each (N, 2) px) fall in each cell of a `grid`
    (cols, rows) over the image."""
    cols, rows = grid
    counts = np.zeros((rows, cols), int)
    width, height = image_size
    for points in views_px:
        c = np.clip((points[:, 0] / width * cols).astype(int), 0, cols - 1)
        r = np.clip((points[:, 1] / height * rows).astype(int), 0, rows - 1)
        np.add.at(counts, (r, c), 1)
    return Coverage(grid, counts)
