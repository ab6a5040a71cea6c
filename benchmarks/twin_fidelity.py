"""Fidelity of the digital twin: how fast it renders, and how true its images are.

A 1280 x 1024 camera (1.3 megapixels, f = 1700 px, mild distortion) and the digital
twin's renderer at 3 x 3 samples per pixel. Prints four tables:
1. Render speed on one core (cv2.setNumThreads(1), the process pinned to core 0):
   the Renderer's constructor, then the first and the median time of render() over
   several board poses, for a chessboard, a symmetric circle grid and a ChArUco board,
   with blur (0.6 px) and noise (1.5 grey levels). Goal: at most 0.5 s per image.
2. Chessboard corner accuracy on noise-free renders, against the projected truth: plain
   OpenCV (findChessboardCorners, then cornerSubPix with winSize (11, 11), as OpenCV's
   calibration tutorial does) and rotvis's detect_target, at three blurs. Goal: below
   0.05 px RMS.
3. The perspective bias of circle centres (the 7 x 7 grid of 15 mm spacing and 7.5 mm
   dots that localization uses), over distance and tilt, on a distortion-free camera
   with the same K: the error of rotvis's detected centres against the projected true
   centres, the exact perspective bias (centre of the dot's projected ellipse minus the
   projected centre, `core.geometry.circle_bias`), and what is left of the error once the bias
   is taken off (the detector's own error).
4. Whether the corners' errors are the renderer's sampling or the detector's: rotvis's
   corner errors on the poses of table 2 (blur 0.6 px, as the scenarios render) at 3 x 3
   and 6 x 6 samples per pixel, and how much the two differ corner by corner.
5. Why the blur comes before the pixels: rotvis's corner errors on the poses of table 2
   when the blur (0.6 px) acts on the image the lens forms, as the renderer does, and
   when it acts on the pixels of a sharp render instead (the twin's order before): the
   pixels alias the sharp edges they integrate, and no later blur takes that back.

Errors are image distances in pixels (origin at the centre of the top-left pixel);
poses map board to camera (mm), x_cam = R @ x_board + t, board frame of `core.geometry.targets`.
Everything runs on one core; the whole run takes about 50 s.

Run: .venv/bin/python benchmarks/twin_fidelity.py
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.detection.points import NotFound, detect_target  # noqa: E402
from core.geometry.camera import CameraModel  # noqa: E402
from core.geometry.circle_bias import ellipse_centre_bias_px  # noqa: E402
from core.geometry.targets import Target  # noqa: E402
from core.twin.poses import board_views  # noqa: E402
from core.twin.render import Renderer  # noqa: E402

K = np.array([[1700.0, 0.0, 641.3], [0.0, 1700.0, 509.2], [0.0, 0.0, 1.0]])
CAMERA = CameraModel(K, [-0.05, 0.28, -0.0015, 0.0016, 0.0], (1280, 1024))
PINHOLE = CameraModel(K, np.zeros(5), CAMERA.image_size)
SUPERSAMPLE = 3

CHESSBOARD = Target("chessboard", (11, 8), 15.0)
CIRCLES = Target("circles", (7, 7), 15.0, diameter_mm=7.5)
CHARUCO = Target("charuco", (8, 6), 30.0, dictionary="DICT_4X4_50", marker_mm=22.0)

SPEED_POSES = 5
SPEED_BLUR_PX, SPEED_NOISE = 0.6, 1.5
SPEED_GOAL_S = 0.5

ACCURACY_POSES = 10
ACCURACY_BLURS_PX = (0.0, 0.5, 1.0)
ACCURACY_GOAL_PX = 0.05
# OpenCV's calibration tutorial: winSize (11, 11), i.e. a 23 x 23 px search window.
SUBPIX_WINDOW = (11, 11)
SUBPIX_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001)

BIAS_DISTANCES_MM = (400.0, 800.0, 1500.0)
BIAS_TILTS_DEG = (0.0, 20.0, 40.0, 60.0)
BIAS_BLUR_PX = 0.6
SAMPLINGS = (SUPERSAMPLE, 2 * SUPERSAMPLE)  # samples per pixel (per side) in table 4
SAMPLING_BLUR_PX = 0.6


def pin_to_one_core() -> str:
    """Make OpenCV single-threaded and pin the process to core 0; says what was done."""
    cv2.setNumThreads(1)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
        return "cv2.setNumThreads(1), pinned to core 0"
    return "cv2.setNumThreads(1) (no sched_setaffinity here: not pinned)"


def truth(camera: CameraModel, target: Target, R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Projected true points (N, 2) px of `target` in the pose (R, t)."""
    return camera.project(target.object_points() @ R.T + t)


def render_speed(renderer: Renderer) -> None:
    """Table 1: render() time per target; the first render also builds the target's print."""
    megapixels = np.prod(CAMERA.image_size) / 1e6
    rng = np.random.default_rng(1)
    print(f"{'target':36s}{'first s':>9s}{'median s':>10s}{'s/Mpx':>8s}  goal")
    for name, target in (("chessboard 11x8, 15 mm", CHESSBOARD),
                         ("circles 7x7, 15 mm, dots 7.5 mm", CIRCLES),
                         ("charuco 8x6, 30 mm, 22 mm DICT_4X4_50", CHARUCO)):
        times = []
        for R, t in board_views(CAMERA, target, SPEED_POSES, rng):
            start = time.perf_counter()
            renderer.render(target, R, t, blur_sigma_px=SPEED_BLUR_PX, noise_std=SPEED_NOISE,
                            rng=rng)
            times.append(time.perf_counter() - start)
        median = float(np.median(times))
        verdict = "met" if median <= SPEED_GOAL_S else "MISSED"
        print(f"{name:36s}{times[0]:9.3f}{median:10.3f}{median / megapixels:8.3f}"
              f"  <= {SPEED_GOAL_S} s: {verdict}")


def plain_opencv_corners(image: np.ndarray) -> np.ndarray | None:
    """findChessboardCorners (default flags) refined by cornerSubPix, or None."""
    found, corners = cv2.findChessboardCorners(image, CHESSBOARD.pattern_size)
    if not found:
        return None
    corners = cv2.cornerSubPix(image, corners, SUBPIX_WINDOW, (-1, -1), SUBPIX_CRITERIA)
    return corners.reshape(-1, 2).astype(float)


def rotvis_corners(image: np.ndarray) -> np.ndarray | None:
    try:
        points, _, _ = detect_target(image, CHESSBOARD)
    except NotFound:
        return None
    return points


def corner_errors(found: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Corner errors (N,) px, in the order of the corners that fits (`_corner_vectors`)."""
    return np.linalg.norm(_corner_vectors(found, expected), axis=1)


def corner_accuracy(renderer: Renderer) -> None:
    """Table 2: corner errors of both detectors over the same noise-free renders."""
    poses = board_views(CAMERA, CHESSBOARD, ACCURACY_POSES, np.random.default_rng(2))
    detectors = (("OpenCV + cornerSubPix 11x11", plain_opencv_corners),
                 ("rotvis detect_target", rotvis_corners))
    print(f"{'blur px':>7s}  {'detector':30s}{'found':>7s}{'RMS px':>9s}{'max px':>9s}  goal")
    for blur in ACCURACY_BLURS_PX:
        images = [(renderer.render(CHESSBOARD, R, t, blur_sigma_px=blur),
                   truth(CAMERA, CHESSBOARD, R, t)) for R, t in poses]
        for name, detect in detectors:
            errors = []
            for image, expected in images:
                found = detect(image)
                if found is not None:
                    errors.append(corner_errors(found, expected))
            if not errors:
                print(f"{blur:7.1f}  {name:30s}{0:7d}")
                continue
            found_count, errors = len(errors), np.concatenate(errors)
            rms = float(np.sqrt(np.mean(errors**2)))
            verdict = "met" if rms < ACCURACY_GOAL_PX else "MISSED"
            print(f"{blur:7.1f}  {name:30s}{found_count:4d}/"
                  f"{len(images):<2d}{rms:9.4f}{errors.max():9.4f}"
                  f"  < {ACCURACY_GOAL_PX}: {verdict}")


def corner_sampling() -> None:
    """Table 4: rotvis's corner errors at each of SAMPLINGS, and their difference."""
    poses = board_views(CAMERA, CHESSBOARD, ACCURACY_POSES, np.random.default_rng(2))
    found = {samples: [rotvis_corners(renderer.render(CHESSBOARD, R, t,
                                                      blur_sigma_px=SAMPLING_BLUR_PX))
                       for R, t in poses]
             for samples, renderer in ((s, Renderer(CAMERA, s)) for s in SAMPLINGS)}
    kept = [k for k in range(len(poses)) if all(found[s][k] is not None for s in SAMPLINGS)]
    errors = {samples: np.concatenate([_corner_vectors(found[samples][k],
                                                       truth(CAMERA, CHESSBOARD, *poses[k]))
                                       for k in kept]) for samples in SAMPLINGS}
    for samples in SAMPLINGS:
        print(f"{samples} x {samples} samples per pixel: RMS and largest error "
              f"{rms_max(errors[samples])} px ({len(kept)} poses)")
    first, second = SAMPLINGS
    print(f"corner by corner, {second} x {second} less {first} x {first}:"
          f"{rms_max(errors[second] - errors[first])} px")


def blur_order(renderer: Renderer) -> None:
    """Table 5: corner errors with the blur before and after the pixels' integration."""
    poses = board_views(CAMERA, CHESSBOARD, ACCURACY_POSES, np.random.default_rng(2))
    orders = {"before the pixels (the renderer)":
              lambda R, t: renderer.render(CHESSBOARD, R, t, blur_sigma_px=SAMPLING_BLUR_PX),
              "on the pixels of a sharp render":
              lambda R, t: np.rint(cv2.GaussianBlur(
                  renderer.render(CHESSBOARD, R, t).astype(np.float32), (0, 0),
                  SAMPLING_BLUR_PX)).astype(np.uint8)}
    for name, image in orders.items():
        errors = [_corner_vectors(found, truth(CAMERA, CHESSBOARD, R, t))
                  for R, t in poses if (found := rotvis_corners(image(R, t))) is not None]
        print(f"blur {name:34s} RMS and largest error {rms_max(np.concatenate(errors))} px "
              f"({len(errors)} poses)")


def _corner_vectors(found: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """found - expected (N, 2) px, the expected corners in the order that fits: the 11 x 8
    board looks alike turned by 180 degrees, so a detector may number its corners from
    either end."""
    return min((found - e for e in (expected, expected[::-1])),
               key=lambda error: np.linalg.norm(error, axis=1).mean())


def centred_pose(target: Target, tilt_deg: float, distance_mm: float):
    """The board tilted about its x axis, its centre on the optical axis at distance_mm."""
    R = cv2.Rodrigues(np.array([np.radians(tilt_deg), 0.0, 0.0]))[0]
    points = target.object_points()
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    return R, np.array([0.0, 0.0, distance_mm]) - R @ centre


def rms_max(errors: np.ndarray) -> str:
    """'RMS max' of error vectors (N, 2) px."""
    lengths = np.linalg.norm(errors, axis=1)
    return f"{np.sqrt(np.mean(lengths**2)):8.4f}{lengths.max():8.4f}"


def circle_bias(renderer: Renderer) -> None:
    """Table 3: detected dot centres against the truth, split into bias and detector error.

    Detected centres are matched to the nearest projected true centre (the errors are
    far below the spacing), so the detector's numbering of the symmetric grid, which
    may come turned or mirrored, does not matter.
    """
    centres_mm = CIRCLES.object_points()[:, :2]
    radius_mm = CIRCLES.dot_diameter_mm / 2
    print(f"{'':18s}{'':8s}{'detected - truth':>16s}{'ellipse centre':>16s}"
          f"{'detected - truth':>18s}")
    print(f"{'':18s}{'':8s}{'(rotvis)':>16s}{'- truth (exact)':>16s}{'- exact bias':>18s}")
    print(f"{'distance mm':>11s}{'tilt':>7s}{'dot px':>8s}"
          f"{'RMS':>8s}{'max':>8s}{'RMS':>8s}{'max':>8s}{'':2s}{'RMS':>8s}{'max':>8s}")
    for distance in BIAS_DISTANCES_MM:
        for tilt in BIAS_TILTS_DEG:
            R, t = centred_pose(CIRCLES, tilt, distance)
            expected = truth(PINHOLE, CIRCLES, R, t)
            bias = ellipse_centre_bias_px(K, R, t, centres_mm, radius_mm)
            dot_px = K[0, 0] * CIRCLES.dot_diameter_mm / distance
            row = f"{distance:11.0f}{tilt:7.0f}{dot_px:8.1f}"
            image = renderer.render(CIRCLES, R, t, blur_sigma_px=BIAS_BLUR_PX)
            try:
                found, _, _ = detect_target(image, CIRCLES)
            except NotFound:
                print(f"{row}{'not found':>16s}{rms_max(bias)}")
                continue
            nearest = np.argmin(np.linalg.norm(found[:, None] - expected[None], axis=2), axis=1)
            if len(set(nearest)) != len(expected):
                print(f"{row}{'mismatched':>16s}{rms_max(bias)}")
                continue
            error = found - expected[nearest]
            print(f"{row}{rms_max(error)}{rms_max(bias)}  {rms_max(error - bias[nearest])}")


def main() -> None:
    how = pin_to_one_core()
    width, height = CAMERA.image_size
    print(f"Camera {width}x{height} ({width * height / 1e6:.2f} Mpx), f {K[0, 0]:.0f} px, "
          f"supersample {SUPERSAMPLE}; {how}")

    start = time.perf_counter()
    renderer = Renderer(CAMERA, SUPERSAMPLE)
    built = time.perf_counter() - start
    print(f"\n1. Render speed, one core (blur {SPEED_BLUR_PX} px, noise {SPEED_NOISE} grey "
          f"levels, {SPEED_POSES} poses each); Renderer constructor: {built:.2f} s")
    render_speed(renderer)

    print(f"\n2. Chessboard 11x8 corner accuracy, noise-free, {ACCURACY_POSES} poses, "
          "against the projected truth")
    corner_accuracy(renderer)

    print("\n3. Circle-centre perspective bias: circles 7x7, 15 mm, dots 7.5 mm, noise-free,\n"
          f"   board centred and tilted about its x axis, blur {BIAS_BLUR_PX} px, distortion-free "
          "camera with the same K;\n"
          f"   dot px: the dots' diameter face-on; errors px over the {CIRCLES.point_count} dots")
    circle_bias(Renderer(PINHOLE, SUPERSAMPLE))

    print(f"\n4. Chessboard corners at {' and '.join(f'{s} x {s}' for s in SAMPLINGS)} samples "
          f"per pixel, blur {SAMPLING_BLUR_PX} px, noise-free, the poses of table 2")
    corner_sampling()

    print(f"\n5. Chessboard corners with the blur ({SAMPLING_BLUR_PX} px) before or after the "
          "pixels' integration, noise-free, the poses of table 2")
    blur_order(renderer)


if __name__ == "__main__":
    main()
