"""Intrinsics on the real photographs of ../shared/data: rotvis against plain OpenCV.

Plain OpenCV is OpenCV used the plain way on the same images: findChessboardCorners or
findCirclesGrid, cornerSubPix with a 5 x 5 window (half-size 5: the squares of these
boards are 20 to 40 px wide, and OpenCV sample's 11 reaches over neighbouring corners),
calibrateCamera from its own start. rotvis is `rotvis intrinsics` (or `rotvis batch`
for the three cameras of one set). Printed per set: the views used, both RMS
reprojection errors, rotvis's fx against plain OpenCV's and the principal points'
difference. `tests/test_real_photographs.py` holds rotvis to these.

Run: .venv/bin/python benchmarks/real_photographs.py (about a minute).
"""

from __future__ import annotations

import contextlib
import io
import sys
import tempfile
from pathlib import Path

import cv2
import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.geometry.targets import Target  # noqa: E402

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
LEFT = {"type": "chessboard", "grid": [9, 6], "spacing_mm": 1.0}
SETS = {
    "opencv-chessboard-left": LEFT,
    "udacity-carnd-camera-cal": LEFT,
    "boofcv-fisheye-chessboard": {"type": "chessboard", "grid": [6, 4], "spacing_mm": 1.0},
    "boofcv-sony-chessboard": {"type": "chessboard", "grid": [6, 4], "spacing_mm": 30.0},
    "boofcv-bumblebee2-stereo-chessboard": {"type": "chessboard", "grid": [6, 4],
                                            "spacing_mm": 30.0},
    "boofcv-trinocular-ecocheck": {"type": "chessboard", "grid": [9, 13], "spacing_mm": 1.0},
    "boofcv-sony-circlegrid-symmetric": {"type": "circles", "grid": [10, 8], "spacing_mm": 25.0,
                                         "diameter_mm": 15.0},
    "boofcv-sony-circlegrid-asymmetric": {"type": "acircles", "grid": [4, 5],
                                          "spacing_mm": 30.0, "diameter_mm": 20.0},
    "kalibr-aslam-test-images": {"type": "circles", "grid": [7, 5], "spacing_mm": 1.0},
}
# (label, folder, camera sub-folder or None, rotvis options, OpenCV flags)
TABLE = [
    ("opencv-chessboard-left (9x6)", "opencv-chessboard-left", None, [], 0),
    ("boofcv-sony-chessboard (6x4)", "boofcv-sony-chessboard", None, [], 0),
    ("boofcv-bumblebee2 left (6x4)", "boofcv-bumblebee2-stereo-chessboard", None, [], 0),
    ("sony asymmetric circles (4x5)", "boofcv-sony-circlegrid-asymmetric", None, [], 0),
    ("sony symmetric circles (10x8), principal point fixed",
     "boofcv-sony-circlegrid-symmetric", None, ["--fix-principal-point"],
     cv2.CALIB_FIX_PRINCIPAL_POINT),
    *[(f"trinocular ECoCheck (9x13), {name}", "boofcv-trinocular-ecocheck", name, [], 0)
      for name in ("left", "middle", "right")],
    ("fisheye (6x4), rational model", "boofcv-fisheye-chessboard", None,
     ["--model", "rational", "--keep-outliers"], cv2.CALIB_RATIONAL_MODEL),
]


STALLED_PX = 1.5  # an OpenCV RMS over this: its start was too far from the lens
WIDE_ANGLE_START = 0.4  # f over the image's long side, the usual guess for a wide angle


def plain_opencv_points(path, target: Target):
    """(N, 2) points and the image size (w, h) by plain OpenCV, or None for the points."""
    gray = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if target.kind == "chessboard":
        ok, corners = cv2.findChessboardCorners(gray, target.pattern_size)
        if ok:
            corners = cv2.cornerSubPix(gray, corners, (5, 5), (-1, -1),
                                       (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30,
                                        1e-3))
    else:
        grid = (cv2.CALIB_CB_SYMMETRIC_GRID if target.kind == "circles"
                else cv2.CALIB_CB_ASYMMETRIC_GRID)
        ok, corners = cv2.findCirclesGrid(gray, target.pattern_size, flags=grid)
        if not ok:
            ok, corners = cv2.findCirclesGrid(gray, target.pattern_size,
                                              flags=grid | cv2.CALIB_CB_CLUSTERING)
    return (corners.reshape(-1, 2), gray.shape[::-1]) if ok else (None, gray.shape[::-1])


def reference_calibration(paths, target: Target, flags=0, guess=None):
    """Plain OpenCV on the images where plain OpenCV finds the target (first image size):
    (RMS px, camera matrix, distortion, views)."""
    object_points, image_points, size = [], [], None
    for path in paths:
        corners, image_size = plain_opencv_points(path, target)
        if corners is not None and size in (None, image_size):
            size = image_size
            object_points.append(target.object_points().astype(np.float32))
            image_points.append(corners.astype(np.float32))
    k = np.eye(3) if guess is None else guess
    if guess is not None:
        flags |= cv2.CALIB_USE_INTRINSIC_GUESS
    rms, k, d, *_ = cv2.calibrateCamera(object_points, image_points, size, k, None, flags=flags)
    return rms, k, d.ravel(), len(object_points)


def rotvis_calibration(images: list[Path], spec: dict, options: list[str]) -> dict:
    """The camera section `rotvis intrinsics` writes for these images."""
    from app.cli.main import main

    with tempfile.TemporaryDirectory() as folder:
        frames = [{"image": str(p), "camera": "main", "target": "board", "role": "intrinsics"}
                  for p in images]
        manifest = Path(folder) / "imageset.yaml"
        manifest.write_text(yaml.safe_dump({"rotvis_imageset": 1, "targets": {"board": spec},
                                            "cameras": {"main": {}}, "frames": frames}))
        out = Path(folder) / "calibration.yaml"
        with contextlib.redirect_stdout(io.StringIO()):
            code = main(["intrinsics", str(manifest), "-o", str(out), "-q", "--allow-outside",
                         *options])
        if code != 0:
            raise SystemExit(f"rotvis intrinsics failed on {images[0].parent}")
        return yaml.safe_load(out.read_text())["cameras"]["main"]


def main() -> None:
    if not DATA.is_dir():
        raise SystemExit(f"no photographs: {DATA} is absent")
    print("| set | views | rotvis RMS px | plain OpenCV RMS px | fx | cx, cy |")
    print("|---|---|---|---|---|---|")
    for label, folder, camera, options, flags in TABLE:
        spec = SETS[folder]
        images = sorted((DATA / folder / (camera or "")).glob("*.jpg"))
        ours = rotvis_calibration(images, spec, options)
        target = Target.from_spec(spec, folder)
        rms, ref, _, views = reference_calibration(images, target, flags)
        stalls = ""
        if rms > STALLED_PX:  # from OpenCV's own start: give it a wide-angle lens's guess
            width, height = ours["image_size"]
            f = WIDE_ANGLE_START * max(width, height)
            start = np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1]])
            restarted, ref, _, _ = reference_calibration(images, target, flags, start)
            stalls = f" (stalls; {restarted:.3f} from f = {WIDE_ANGLE_START} x the long side)"
        k = np.array(ours["camera_matrix"])
        fx = f"{100 * (k[0, 0] / ref[0, 0] - 1):+.2f} %"
        centre = ("fixed" if flags & cv2.CALIB_FIX_PRINCIPAL_POINT else
                  f"{k[0, 2] - ref[0, 2]:+.2f}, {k[1, 2] - ref[1, 2]:+.2f} px")
        print(f"| {label} | {ours['views_used']} ({views}) | {ours['rms_px']:.3f} | "
              f"{rms:.3f}{stalls} | {fx} | {centre} |")


if __name__ == "__main__":
    main()
