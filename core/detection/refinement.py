"""Chessboard corners refined to sub-pixel accuracy, each with how well it was found.

Every corner is first the saddle point of the smoothed image (`saddle_fit`). Where that
fit is not a clean saddle (the quadratic is not a saddle, the fit does not converge, the
corner moves further than the finder can be off, or the image about it is far less
symmetric than about the view's other corners: glare, the code dots of an ECoCheck
board, blur, JPEG blocks), the corner is refined again by the saddle fit over a smaller
and a larger window and by OpenCV's cornerSubPix over a window fitted to the square,
and the candidate that leaves the image most symmetric about it is kept. No corner is
lost: at worst the finder's own estimate is kept, with the error that says so.

How well a corner was found is measured the same way for every method, by the image's
symmetry under a half turn about it (`symmetry_error`): a chessboard corner seen in
perspective is where two straight edges cross, and the image is symmetric about it. The
result's `sigma_scale` is each corner's error so measured over the median error of the
view's clean saddles, and 1 for those: the solvers' noise model holds for the clean
corners, and a corner found less well is trusted less by that factor.

Images are uint8 or uint16 (core.detection.depth); every fit and error is computed in
8-bit grey levels (`grey_levels`), whatever the depth.

Points are in pixels with the origin at the centre of the top-left pixel (OpenCV).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.detection.depth import grey_levels

SADDLE_WEIGHT_PER_HALF = 0.35  # the fits' Gaussian weight: its sigma over the window's half
SADDLE_ITERATIONS = 20  # of the corners' saddle fit; 3 to 6 are usual
SADDLE_TOLERANCE_PX = 1e-4  # the saddle fit stops when a step is shorter
# A saddle is not clean when the image about it is this many times less symmetric than
# about the view's median clean saddle, and its error so measured is over CLEAN_ERROR_PX.
# That error is a relative measure: the photographs of ../shared/data give medians of
# 0.003 to 0.015 px a view where their reprojection errors are ten times that; the twin's
# renders 0.0008 px, and 3.1 times that at most (4 of its 13992 corners over 3 times)
POOR_SYMMETRY = 3.0
CLEAN_ERROR_PX = 0.005
SMALLER_WINDOW, LARGER_WINDOW = 0.6, 1.6  # the fallback saddle fits' windows, times the first
LARGEST_WINDOW_PER_SQUARE = 0.45  # a window's half never reaches the next corner
SUBPIX_WINDOW_PER_SQUARE = 0.25  # cornerSubPix's half window, per px of square
SUBPIX_CRITERIA = (3, 40, 1e-3)  # cv2.TERM_CRITERIA_EPS + MAX_ITER, 40 steps, 0.001 px
# A corner of a sigma scale over this was found poorly (a highlight on it, say): the grid
# check does not judge the view by it, the intrinsics step leaves it out of its fit.
POOR_POINT_SCALE = 2.0


@dataclass(frozen=True, eq=False)
class RefinedCorners:
    """Corners (N, 2) px and each one's error over a clean saddle's of its view (N,),
    1 for the clean saddles, more for the corners found less well."""

    points_px: np.ndarray
    sigma_scale: np.ndarray


def refine_corners(gray: np.ndarray, start: np.ndarray, half: int, sigma: float,
                   square_px: float, most_move_px: float) -> RefinedCorners:
    """Corners near `start` (N, 2) px of a grey image (uint8 or uint16), by the saddle
    fit over a window of `half` px of the image smoothed by a Gaussian of `sigma` px,
    with the fallbacks (see the module) where the saddle is not clean. `square_px`: the
    board's smallest square in the image; `most_move_px`: how far the finder's estimate
    can be off."""
    import cv2

    larger = int(min(max(half + 1, round(LARGER_WINDOW * half)),
                     max(half, LARGEST_WINDOW_PER_SQUARE * square_px)))
    pad = larger + int(3 * sigma) + 4
    (u0, v0), (u1, v1) = (np.floor(start.min(axis=0)).astype(int) - pad,
                          np.ceil(start.max(axis=0)).astype(int) + pad)
    u0, v0 = max(u0, 0), max(v0, 0)
    region = cv2.GaussianBlur(grey_levels(gray[v0:v1, u0:u1]), (0, 0), sigma)
    origin = np.array([u0, v0], float)
    first = start - origin
    corners, good = saddle_fit(region, first, half)
    good &= np.linalg.norm(corners - first, axis=1) <= most_move_px
    error = symmetry_error(region, corners, half)
    typical = max(CLEAN_ERROR_PX, float(np.median(error[good] if good.any() else error)))
    clean = good & (error <= POOR_SYMMETRY * typical)
    scale = np.ones(len(start))
    poor = np.flatnonzero(~clean)
    if len(poor):
        candidates = [(corners[poor], good[poor])]
        for window in sorted({max(2, round(SMALLER_WINDOW * half)), larger} - {half}):
            moved, converged = saddle_fit(region, first[poor], window)
            candidates.append((moved, converged))
        subpix_half = int(np.clip(round(SUBPIX_WINDOW_PER_SQUARE * square_px), 2, 15))
        source, offset = _subpix_source(gray, start[poor], subpix_half)
        subpix = cv2.cornerSubPix(source, (start[poor] - offset).astype(np.float32).reshape(
            -1, 1, 2), (subpix_half, subpix_half), (-1, -1), SUBPIX_CRITERIA
        ).reshape(-1, 2).astype(float) + offset - origin
        candidates.append((subpix, np.ones(len(poor), bool)))
        candidates.append((first[poor], np.ones(len(poor), bool)))  # the finder's own
        best, best_error = first[poor].copy(), np.full(len(poor), np.inf)
        for points, valid in candidates:
            valid = valid & (np.linalg.norm(points - first[poor], axis=1) <= most_move_px)
            trial = np.where(valid, symmetry_error(region, points, half), np.inf)
            better = trial < best_error
            best[better], best_error[better] = points[better], trial[better]
        corners[poor] = best
        scale[poor] = np.maximum(1.0, best_error / typical)
    return RefinedCorners(corners + origin, scale)


def _subpix_source(gray: np.ndarray, start: np.ndarray, half: int
                   ) -> tuple[np.ndarray, np.ndarray]:
    """The image cornerSubPix refines `start` (M, 2) px on, with `half` px windows, and
    its top-left pixel's position (2,) px in `gray`: an 8-bit image itself (cornerSubPix
    takes it), a deeper one's grey levels (float32, which it takes too) over the points
    and four windows beyond them (cornerSubPix keeps a corner's start where it ends more
    than a window from it; where the image ends, the part ends there too)."""
    if gray.dtype == np.uint8:
        return gray, np.zeros(2)
    reach = 4 * (half + 1)
    height, width = gray.shape
    (u0, v0), (u1, v1) = (np.floor(start.min(axis=0)).astype(int) - reach,
                          np.ceil(start.max(axis=0)).astype(int) + reach + 1)
    u0, v0, u1, v1 = max(u0, 0), max(v0, 0), min(u1, width), min(v1, height)
    return grey_levels(gray[v0:v1, u0:u1]), np.array([u0, v0], float)


def _window(half: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The offsets (K,) dx, dy px of a window of `half` px and their Gaussian weights."""
    dy, dx = (a.ravel() for a in np.mgrid[-half:half + 1, -half:half + 1].astype(float))
    weight = np.exp(-(dx ** 2 + dy ** 2) / (2 * (SADDLE_WEIGHT_PER_HALF * half) ** 2))
    return dx, dy, weight


def _sample(region: np.ndarray, points: np.ndarray, half: int) -> np.ndarray:
    """The region bilinearly at every point (M, 2) px plus every whole-pixel offset of a
    window of `half` px: (M, 2 * half + 1, 2 * half + 1), rows dy, columns dx.

    The offsets are whole pixels, so every sample of a point has the point's own
    fractional position and weights: each point's window is one block of whole pixels
    one larger than the window, combined by those four weights. A block that would
    leave the region is moved into it: a window reaching past the image's edge (or a
    corner that wandered off) is then sampled beside its point, where no fit is right."""
    side = 2 * half + 2
    whole = np.floor(points)
    fx, fy = (points - whole).T[:, :, None, None]
    height, width = region.shape
    cols = np.clip(whole[:, 0].astype(int) - half, 0, width - side)
    rows = np.clip(whole[:, 1].astype(int) - half, 0, height - side)
    blocks = np.lib.stride_tricks.sliding_window_view(region, (side, side))[rows, cols]
    return ((1 - fy) * ((1 - fx) * blocks[:, :-1, :-1] + fx * blocks[:, :-1, 1:])
            + fy * ((1 - fx) * blocks[:, 1:, :-1] + fx * blocks[:, 1:, 1:]))


def saddle_fit(region: np.ndarray, start: np.ndarray, half: int
               ) -> tuple[np.ndarray, np.ndarray]:
    """Corners (M, 2) px of the smoothed `region` as its saddle points, each from a
    weighted quadratic fit over a window of `half` px around it, and whether each fit is
    a clean one (M,): a saddle at every step, converged.

    The image of a chessboard seen in perspective is symmetric under a half turn about
    a corner, and so is the smoothed image, whose saddle point the corner therefore is
    exactly. The fit samples the window at points symmetric about the current estimate
    (bilinear interpolation) and moves to the saddle of the quadratic; repeated, this
    stops where the window is symmetric about the corner. cornerSubPix is biased on the
    twin's renders by where the corner falls among the pixels and by the view's
    obliquity (0.011 px RMS on noise-free renders of the offset sweep, and a roll of the
    pattern growing with the pan angle, which tilted the fitted axis by its own sigma);
    the saddle fit leaves 0.003 px and no roll. What is left grows with the obliquity
    (0.002 px face-on, 0.007 px at 40 degrees on the twin's sharp renders) and with
    where the corner falls among the pixels: sampling a sharp edge aliases (on renders
    blurred by 0.6 px before the pixels, as the twin's are, 0.002 px RMS). A fit that is
    not a saddle stops where it is.
    """
    dx, dy, weight = _window(half)
    design = np.column_stack([dx * dx, dx * dy, dy * dy, dx, dy, np.ones_like(dx)])
    fit = np.linalg.solve(design.T @ (design * weight[:, None]), (design * weight[:, None]).T)
    corners = start.astype(float).copy()
    active = np.ones(len(corners), bool)
    saddle = np.ones(len(corners), bool)
    for _ in range(SADDLE_ITERATIONS):
        moving = np.flatnonzero(active)
        samples = _sample(region, corners[moving], half).reshape(len(moving), -1)
        a, b, c, d, e, _ = (samples @ fit.T).T
        det = 4 * a * c - b * b
        not_saddle = det >= 0
        saddle[moving[not_saddle]] = False
        active[moving[not_saddle]] = False
        step = np.column_stack([b * e - 2 * c * d, b * d - 2 * a * e]) / np.where(
            not_saddle, -1.0, det)[:, None]
        step = np.clip(step, -half, half)
        step[not_saddle] = 0.0
        corners[moving] += step
        active[moving[np.abs(step).max(axis=1) < SADDLE_TOLERANCE_PX]] = False
        if not active.any():
            break
    return corners, saddle & ~active


def symmetry_error(region: np.ndarray, points: np.ndarray, half: int) -> np.ndarray:
    """Each point's (M, 2) px estimated error as a corner (M,), px per coordinate: how far
    the centre of the region's half-turn symmetry is from it, and how well that centre
    is determined, over a window of `half` px with the saddle fit's weights.

    With r(d) = I(p + d) - I(p - d) and G(d) the mean of the gradients at p + d and
    p - d taken with their signs (both are one gradient where p is the centre), the
    centre is p + delta with delta = -(sum w G G^T)^-1 sum w G r / 2 to first order, and
    the residual s^2 = sum w (r + 2 G delta)^2 / sum w left by it gives delta's
    covariance s^2 / 4 (sum w G G^T)^-1 (sum w^2 G G^T) (sum w G G^T)^-1. The error is
    sqrt(|delta|^2 / 2 + trace / 2): the corner's offset and its spread, per coordinate.
    """
    _, _, weight = _window(half)
    grid = _sample(region, points, half + 1)  # rows dy, columns dx
    values = grid[:, 1:-1, 1:-1].reshape(len(points), -1)  # offset K-1-k is -(offset k)
    gx = 0.5 * (grid[:, 1:-1, 2:] - grid[:, 1:-1, :-2]).reshape(len(points), -1)
    gy = 0.5 * (grid[:, 2:, 1:-1] - grid[:, :-2, 1:-1]).reshape(len(points), -1)
    r = values - values[:, ::-1]
    gx, gy = 0.5 * (gx - gx[:, ::-1]), 0.5 * (gy - gy[:, ::-1])
    weights = np.column_stack([weight, weight ** 2])
    # sum w G G^T and sum w^2 G G^T, each entry for every point
    (sxx, qxx), (sxy, qxy), (syy, qyy) = ((g @ weights).T for g in (gx * gx, gx * gy, gy * gy))
    bx, by = (gx * r) @ weight, (gy * r) @ weight
    det = np.maximum(sxx * syy - sxy * sxy, 1e-12)
    delta_x = -0.5 * (syy * bx - sxy * by) / det
    delta_y = -0.5 * (sxx * by - sxy * bx) / det
    residual = r + 2 * (gx * delta_x[:, None] + gy * delta_y[:, None])
    s2 = residual ** 2 @ weight / weight.sum()
    ixx, ixy, iyy = syy / det, -sxy / det, sxx / det  # (sum w G G^T)^-1
    # trace of inverse @ q @ inverse, written out for the symmetric 2 x 2 matrices
    cxx = ixx * (qxx * ixx + qxy * ixy) + ixy * (qxy * ixx + qyy * ixy)
    cyy = ixy * (qxx * ixy + qxy * iyy) + iyy * (qxy * ixy + qyy * iyy)
    spread = 0.25 * s2 * (cxx + cyy)
    return np.sqrt(0.5 * (delta_x ** 2 + delta_y ** 2) + 0.5 * spread)
