"""Intrinsics on the real photographs of ../shared/data: rotvis against the best of plain
OpenCV's pipelines on the same images.

Plain OpenCV is OpenCV used the plain way, each pipeline from its own start:
- chessboards: (a) findChessboardCorners and cornerSubPix with a 5 x 5 window (half-size
  5: the squares of these boards are 20 to 60 px wide, and OpenCV sample's 11 reaches
  over neighbouring corners), (b) findChessboardCornersSB, (c) findChessboardCornersSB
  with CALIB_CB_ACCURACY;
- circle grids: findCirclesGrid without and with CALIB_CB_CLUSTERING;
then calibrateCamera on the views it found (of the images' most common size), from a
wide-angle lens's guess where its own start stalls. The best pipeline is the one that
keeps the most views, then the lowest RMS. rotvis is `rotvis intrinsics`.

Printed per set: the views kept, RMS, fx, fy, cx, cy of rotvis and of each pipeline,
rotvis's sigmas (the camera section's focal_std_px, principal_point_std_px), and each
pipeline's difference from rotvis in rotvis's sigmas (the best pipeline starred).
`tests/test_real_photographs.py` holds rotvis to the best one: at least as many views,
and within one of its sigmas.

Run: .venv/bin/python benchmarks/real_photographs.py (two to three minutes), or on a
folder of photographs of one camera that is not in ../shared/data:
.venv/bin/python benchmarks/real_photographs.py --folder DIR --grid 9x6 [--type chessboard]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
import tempfile
from collections import Counter
from dataclasses import dataclass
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


@dataclass(frozen=True)
class Row:
    """One camera of one set: its label, folder, the glob of its images within it, the
    options of `rotvis intrinsics` and the matching OpenCV calibration flags."""

    label: str
    folder: str
    pattern: str = "*.jpg"
    options: tuple[str, ...] = ()
    flags: int = 0


# Every folder of ../shared/data but kalibr-aslam-test-images, whose one image cannot
# calibrate a camera (it is in the detection checks)
TABLE = [
    Row("opencv-chessboard-left (9x6)", "opencv-chessboard-left"),
    Row("udacity car camera (9x6), boards cut by the frame", "udacity-carnd-camera-cal"),
    Row("boofcv-sony-chessboard (6x4)", "boofcv-sony-chessboard"),
    Row("boofcv-bumblebee2 left (6x4)", "boofcv-bumblebee2-stereo-chessboard", "left*.jpg"),
    Row("boofcv-bumblebee2 right (6x4)", "boofcv-bumblebee2-stereo-chessboard", "right*.jpg"),
    Row("sony asymmetric circles (4x5)", "boofcv-sony-circlegrid-asymmetric"),
    Row("sony symmetric circles (10x8), principal point fixed",
        "boofcv-sony-circlegrid-symmetric", options=("--fix-principal-point",),
        flags=cv2.CALIB_FIX_PRINCIPAL_POINT),
    *[Row(f"trinocular ECoCheck (9x13), {name}", "boofcv-trinocular-ecocheck", f"{name}/*.jpg")
      for name in ("left", "middle", "right")],
    Row("fisheye (6x4), rational model", "boofcv-fisheye-chessboard",
        options=("--model", "rational", "--keep-outliers"), flags=cv2.CALIB_RATIONAL_MODEL),
]

STALLED_PX = 1.5  # an OpenCV RMS over this: its start was too far from the lens
WIDE_ANGLE_START = 0.4  # f over the image's long side, the usual guess for a wide angle
SUBPIX_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)


def _classic(gray, size):
    ok, corners = cv2.findChessboardCorners(gray, size)
    if ok:
        corners = cv2.cornerSubPix(gray, corners, (5, 5), (-1, -1), SUBPIX_CRITERIA)
    return ok, corners


def _circles(kind: str, clustering: bool):
    grid = cv2.CALIB_CB_SYMMETRIC_GRID if kind == "circles" else cv2.CALIB_CB_ASYMMETRIC_GRID
    flags = grid | (cv2.CALIB_CB_CLUSTERING if clustering else 0)
    return lambda gray, size: cv2.findCirclesGrid(gray, size, flags=flags)


def pipelines(target: Target) -> dict:
    """Plain OpenCV's point finders for `target`, by name: gray, pattern size -> ok, points."""
    if target.kind == "chessboard":
        return {"findChessboardCorners + cornerSubPix 5x5": _classic,
                "findChessboardCornersSB": lambda g, s: cv2.findChessboardCornersSB(g, s),
                "findChessboardCornersSB, ACCURACY": lambda g, s: cv2.findChessboardCornersSB(
                    g, s, flags=cv2.CALIB_CB_ACCURACY)}
    return {"findCirclesGrid": _circles(target.kind, False),
            "findCirclesGrid, CLUSTERING": _circles(target.kind, True)}


def _plain(gray, target: Target):
    """OpenCV the plain way: findChessboardCorners and cornerSubPix 5 x 5, or
    findCirclesGrid, with clustering where it fails without."""
    if target.kind == "chessboard":
        return _classic(gray, target.pattern_size)
    ok, centres = _circles(target.kind, False)(gray, target.pattern_size)
    return (ok, centres) if ok else _circles(target.kind, True)(gray, target.pattern_size)


def plain_opencv_points(path, target: Target, finder=None):
    """(N, 2) points by one of plain OpenCV's pipelines (`pipelines`; default `_plain`),
    None where it finds nothing, and the image size (w, h)."""
    gray = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    ok, corners = (finder(gray, target.pattern_size) if finder else _plain(gray, target))
    return (corners.reshape(-1, 2) if ok else None), gray.shape[::-1]


@dataclass(frozen=True)
class Reference:
    """One plain OpenCV calibration: its name, RMS px, camera matrix, views kept."""

    name: str
    rms_px: float
    camera_matrix: np.ndarray
    views: int


def reference_calibration(paths, target: Target, flags=0, guess=None, finder=None):
    """One plain OpenCV pipeline on the images of the most common size where it finds the
    target: (RMS px, camera matrix, distortion, views)."""
    found = [plain_opencv_points(p, target, finder) for p in paths]
    sizes = Counter(size for points, size in found if points is not None)
    if not sizes:
        return np.inf, None, None, 0
    size = sizes.most_common(1)[0][0]
    image_points = [p.astype(np.float32) for p, s in found if p is not None and s == size]
    object_points = [target.object_points().astype(np.float32)] * len(image_points)
    k = np.eye(3) if guess is None else guess
    if guess is not None:
        flags |= cv2.CALIB_USE_INTRINSIC_GUESS
    try:
        rms, k, d, *_ = cv2.calibrateCamera(object_points, image_points, size, k, None,
                                            flags=flags)
    except cv2.error:
        return np.inf, None, None, len(image_points)
    return rms, k, d.ravel(), len(image_points)


def opencv_references(paths, target: Target, flags: int, image_size) -> list[Reference]:
    """Every plain OpenCV pipeline's calibration, each restarted from a wide-angle lens's
    guess where its own start stalls (RMS over STALLED_PX)."""
    out = []
    width, height = image_size
    f = WIDE_ANGLE_START * max(width, height)
    start = np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1]])
    for name, finder in pipelines(target).items():
        rms, k, _, views = reference_calibration(paths, target, flags, finder=finder)
        if views and rms > STALLED_PX:
            restarted, k2, _, _ = reference_calibration(paths, target, flags, start, finder)
            if restarted < rms:
                rms, k = restarted, k2
        out.append(Reference(name, float(rms), k, views))
    return out


def best_reference(references: list[Reference]) -> Reference:
    """The pipeline that keeps the most views, then fits them best."""
    return min(references, key=lambda r: (-r.views, r.rms_px))


def rotvis_calibration(images: list[Path], spec: dict, options) -> dict:
    """The camera section `rotvis intrinsics` writes for these images."""
    from app.cli.main import main

    with tempfile.TemporaryDirectory() as folder:
        frames = [{"image": str(p), "camera": "main", "target": "board", "role": "intrinsics"}
                  for p in images]
        manifest = Path(folder) / "imageset.yaml"
        manifest.write_text(yaml.safe_dump({"rotvis_imageset": 1, "targets": {"board": spec},
                                            "cameras": {"main": {}}, "frames": frames}))
        out = Path(folder) / "calibration.yaml"
        with contextlib.redirect_stdout(io.StringIO()), \
                contextlib.redirect_stderr(io.StringIO()):
            code = main(["intrinsics", str(manifest), "-o", str(out), "-q", "--allow-outside",
                         *options])
        if code != 0:
            raise SystemExit(f"rotvis intrinsics failed on {images[0].parent}")
        return yaml.safe_load(out.read_text())["cameras"]["main"]


def comparison(camera: dict, reference: Reference, fixed_centre: bool) -> dict[str, float]:
    """rotvis's fx, fy (and cx, cy unless fixed) less `reference`'s, in rotvis's sigmas."""
    k, ref = np.array(camera["camera_matrix"]), reference.camera_matrix
    sigma = dict(zip(("fx", "fy", "cx", "cy"),
                     camera["focal_std_px"] + camera["principal_point_std_px"], strict=True))
    where = {"fx": (0, 0), "fy": (1, 1), "cx": (0, 2), "cy": (1, 2)}
    names = ("fx", "fy") if fixed_centre else ("fx", "fy", "cx", "cy")
    return {n: float((k[where[n]] - ref[where[n]]) / sigma[n]) for n in names}


def measure(images: list[Path], spec: dict, options=(), flags=0):
    """rotvis's camera section and plain OpenCV's calibrations of these images."""
    camera = rotvis_calibration(images, spec, options)
    target = Target.from_spec(spec, "board")
    return camera, opencv_references(images, target, flags, camera["image_size"])


def print_rows(label: str, camera: dict, references: list[Reference], flags: int) -> None:
    k = np.array(camera["camera_matrix"])
    fixed = bool(flags & cv2.CALIB_FIX_PRINCIPAL_POINT)
    sigmas = camera["focal_std_px"] + ([] if fixed else camera["principal_point_std_px"])
    print(f"| {label}: rotvis | {camera['views_used']} | {camera['rms_px']:.3f} | "
          f"{k[0, 0]:.2f} | {k[1, 1]:.2f} | {k[0, 2]:.2f} | {k[1, 2]:.2f} | "
          f"{', '.join(f'{s:.2f}' for s in sigmas)} | |")
    best = best_reference(references)
    for r in references:
        if r.camera_matrix is None:
            print(f"| {'*' if r is best else ''}{r.name} | {r.views} | | | | | | | |")
            continue
        m = r.camera_matrix
        apart = comparison(camera, r, fixed)
        print(f"| {'*' if r is best else ''}{r.name} | {r.views} | {r.rms_px:.3f} | "
              f"{m[0, 0]:.2f} | {m[1, 1]:.2f} | {m[0, 2]:.2f} | {m[1, 2]:.2f} | | "
              f"{', '.join(f'{v:+.2f}' for v in apart.values())} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--folder", type=Path, help="photographs of one camera (*.jpg, *.png)")
    parser.add_argument("--grid", help="the target's grid, COLSxROWS (with --folder)")
    parser.add_argument("--type", default="chessboard", help="chessboard, circles, acircles")
    args = parser.parse_args()
    print("| set: pipeline | views | RMS px | fx | fy | cx | cy | rotvis σ (fx, fy, cx, cy) "
          "| rotvis less it, in rotvis σ |")
    print("|---|---|---|---|---|---|---|---|---|")
    if args.folder:
        cols, rows = map(int, args.grid.split("x"))
        spec = {"type": args.type, "grid": [cols, rows], "spacing_mm": 1.0}
        images = sorted(p for p in args.folder.iterdir() if p.suffix.lower() in (".jpg", ".png"))
        print_rows(str(args.folder), *measure(images, spec), 0)
        return
    if not DATA.is_dir():
        raise SystemExit(f"no photographs: {DATA} is absent")
    for row in TABLE:
        images = sorted((DATA / row.folder).glob(row.pattern))
        camera, references = measure(images, SETS[row.folder], row.options, row.flags)
        print_rows(row.label, camera, references, row.flags)


if __name__ == "__main__":
    main()
