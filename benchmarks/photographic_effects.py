"""rotvis's corners beside plain OpenCV's on the twin's images with photographic effects.

For each effect of `rotvis simulate` at a few strengths (and all of them together), the
twin renders its `intrinsics` set (the main camera, 1224 x 1025 px, an 11x8 chessboard of
15 mm squares in 15 poses a seed, on top of the twin's own 1.5 grey levels of noise and
0.6 px of blur) into image files, as `rotvis simulate` writes them. On the same files:
- rotvis: its detector (`core.detection.images.detect_file`, what `rotvis intrinsics`
  and `rotvis batch` run), over the corners it trusts: a corner it found less well than
  its view's others by more than POOR_POINT_SCALE (a highlight on it, say) is left out of
  the intrinsics fit and weighed down in the joint adjustment, so its error is not one
  the calibration takes in;
- cornerSubPix: findChessboardCorners (adaptive threshold, normalized image) then
  cornerSubPix with a 5 x 5 half-window (11 x 11 px) as OpenCV's tutorial does;
- SB: findChessboardCornersSB;
- SB accuracy: findChessboardCornersSB with CALIB_CB_ACCURACY.
A view is kept when the pipeline gives every corner; a corner's error is its distance
from the truth, the true pose projected through the true camera (with motion blur: the
pose at mid-exposure). Printed per row: views kept, and the RMS and 95th percentile (px)
of the kept views' corner errors, for each pipeline. With edge roughness the print itself
is off the design (the truth) by a smooth field: a detector that fits the edges over a
wider window around a corner averages more of it away.

Run: .venv/bin/python benchmarks/photographic_effects.py [--seeds N] (13 minutes of CPU a
seed, on one core; the glare cases take half of it, OpenCV's classic finder and both SB
finders searching long where a highlight breaks the board).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.calibration.document import load_calibration  # noqa: E402
from core.detection.images import detect_file  # noqa: E402
from core.detection.refinement import POOR_POINT_SCALE  # noqa: E402
from core.formats.imageset import load_imageset  # noqa: E402
from core.geometry.kinematics import Pose  # noqa: E402
from core.geometry.targets import Target  # noqa: E402
from core.jobs import run_job  # noqa: E402
from core.twin.photographic import Effects  # noqa: E402
from core.twin.scenarios import SimulationOptions, simulate  # noqa: E402

SUBPIX_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
PIPELINES = ("rotvis", "cornerSubPix", "SB", "SB accuracy")
MODERATE = Effects(defocus_px=2.0, motion_px=4.0, motion_deg=30.0, glare_count=1,
                   glare_px=12.0, glare_peak=200.0, roughness_mm=0.05)
# (label, effects, JPEG quality or None)
CASES = [
    ("none (the twin's noise and blur)", Effects(), None),
    ("JPEG quality 95", Effects(), 95),
    ("JPEG quality 85", Effects(), 85),
    ("JPEG quality 75", Effects(), 75),
    ("defocus 1 px", Effects(defocus_px=1.0), None),
    ("defocus 2 px", Effects(defocus_px=2.0), None),
    ("defocus 4 px", Effects(defocus_px=4.0), None),
    ("motion 2 px at 30 deg", Effects(motion_px=2.0, motion_deg=30.0), None),
    ("motion 5 px at 30 deg", Effects(motion_px=5.0, motion_deg=30.0), None),
    ("motion 10 px at 30 deg", Effects(motion_px=10.0, motion_deg=30.0), None),
    ("glare 1 x 12 px at 200", Effects(glare_count=1, glare_px=12.0, glare_peak=200.0), None),
    ("glare 3 x 12 px at 255", Effects(glare_count=3, glare_px=12.0, glare_peak=255.0), None),
    ("roughness 0.02 mm", Effects(roughness_mm=0.02), None),
    ("roughness 0.05 mm", Effects(roughness_mm=0.05), None),
    ("roughness 0.1 mm", Effects(roughness_mm=0.1), None),
    ("all: JPEG 85, defocus 2, motion 4, glare 1 x 12 at 200, roughness 0.05", MODERATE, 85),
]


def opencv_corners(gray: np.ndarray, target: Target, pipeline: str) -> np.ndarray | None:
    """The chessboard's corners (N, 2) px by one of plain OpenCV's pipelines, or None."""
    size = target.pattern_size
    if pipeline == "cornerSubPix":
        found, corners = cv2.findChessboardCorners(gray, size)
        if found:
            corners = cv2.cornerSubPix(gray, corners, (5, 5), (-1, -1), SUBPIX_CRITERIA)
    else:
        flags = cv2.CALIB_CB_ACCURACY if pipeline == "SB accuracy" else 0
        found, corners = cv2.findChessboardCornersSB(gray, size, flags=flags)
    return corners.reshape(-1, 2).astype(float) if found else None


def corner_errors(points_px: np.ndarray, truth_px: np.ndarray) -> np.ndarray:
    """Each corner's distance (N,) px from the truth, in whichever of the two numberings
    (from either end of the board: OpenCV's may start at the far one) fits."""
    return min(np.linalg.norm(points_px - truth_px, axis=1),
               np.linalg.norm(points_px - truth_px[::-1], axis=1), key=np.mean)


def pipeline_errors(path: Path, target: Target, truth_px: np.ndarray) -> dict:
    """{pipeline: the corners' errors (N,) px, or None where it kept no view}."""
    found = detect_file(path, target)
    out = {"rotvis": None}
    if found.found:
        trusted = found.point_sigma_scale() <= POOR_POINT_SCALE
        out["rotvis"] = corner_errors(found.points_px, truth_px)[trusted]
    gray = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    for pipeline in PIPELINES[1:]:
        corners = opencv_corners(gray, target, pipeline)
        out[pipeline] = None if corners is None else corner_errors(corners, truth_px)
    return out


def summary(errors: list) -> tuple[int, float, float]:
    """(views kept, RMS px, 95th percentile px) of a pipeline's per-view errors."""
    kept = [e for e in errors if e is not None]
    if not kept:
        return 0, float("nan"), float("nan")
    every = np.concatenate(kept)
    return len(kept), float(np.sqrt(np.mean(every**2))), float(np.percentile(every, 95))


def case_errors(effects: Effects, jpeg: int | None, seeds: list[int], folder: Path) -> dict:
    """{pipeline: per-view errors} over the seeds' intrinsics sets, rendered into `folder`."""
    errors = {p: [] for p in PIPELINES}
    for seed in seeds:
        out = folder / f"seed{seed}"
        manifest = run_job(simulate("intrinsics", out, seed, SimulationOptions(
            effects=effects, jpeg_quality=jpeg, workers=1)))
        imageset = load_imageset(manifest)
        truth = load_calibration(out / "truth.yaml")
        model = truth.cameras["main"].model
        for frame, pose in zip(imageset.frames, truth.extra["frames"], strict=True):
            target = imageset.targets[frame.target]
            truth_px = model.project(Pose(**pose["board_in_camera"]).apply(
                target.object_points()))
            for pipeline, e in pipeline_errors(imageset.path_of(frame.image), target,
                                               truth_px).items():
                errors[pipeline].append(e)
    return errors


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=1, help="intrinsics sets a case (15 views "
                        "each; default 1)")
    args = parser.parse_args()
    seeds = list(range(args.seeds))
    print(f"{15 * len(seeds)} views a case; per pipeline: views kept, corner error RMS / 95th "
          "percentile px")
    print(f"{'case':74s}" + "".join(f"{p:>22s}" for p in PIPELINES) + f"{'CPU s':>8s}")
    with tempfile.TemporaryDirectory() as folder:
        for label, effects, jpeg in CASES:
            start = time.process_time()
            errors = case_errors(effects, jpeg, seeds, Path(folder) / label.split()[0])
            cells = []
            for pipeline in PIPELINES:
                kept, rms, p95 = summary(errors[pipeline])
                cells.append(f"{kept:3d}  {rms:6.3f} / {p95:6.3f}")
            print(f"{label:74s}" + "".join(f"{c:>22s}" for c in cells)
                  + f"{time.process_time() - start:8.1f}", flush=True)


if __name__ == "__main__":
    main()
