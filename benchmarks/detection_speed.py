"""Detection speed and accuracy on large images: rotvis against plain OpenCV.

Renders (once, kept in build/bench-detection) 24 images of 2592 x 1944 pixels of
an 11 x 8 chessboard with the digital twin, so every corner is known exactly, then
prints, in one run:
- the time just to decode the images (a plain cv2.imread loop, one process);
- the time of rotvis's detection in one process (decode, search a copy reduced to about
  1000 px, refine at full resolution, check; no cache), and on a process pool over
  every core;
- the pool again from the detection cache;
- the time of a plain loop of cv2.findChessboardCornersSB at full resolution, one
  process;
- the RMS corner error of each against the truth (px).
The ratios compare like with like: one process each.

Run: `make benchmark` (or .venv/bin/python benchmarks/detection_speed.py).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.detection.images import detect_files  # noqa: E402
from core.geometry.camera import CameraModel  # noqa: E402
from core.geometry.targets import Target  # noqa: E402
from core.jobs import run_job  # noqa: E402
from core.twin.poses import board_views  # noqa: E402
from core.twin.render import Renderer  # noqa: E402

IMAGES = 24
CAMERA = CameraModel(np.array([[3600.0, 0, 1295.5], [0, 3600.0, 971.5], [0, 0, 1]]),
                     np.array([-0.12, 0.18, 0.0005, -0.0004, 0.0]), (2592, 1944))
BOARD = Target(kind="chessboard", grid=(11, 8), spacing_mm=20.0)
FOLDER = Path(__file__).resolve().parents[1] / "build" / "bench-detection"


def render_images() -> tuple[list[Path], list[np.ndarray]]:
    """The test images and the true corners (N, 2) of each, rendered once and kept."""
    FOLDER.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(2026)
    poses = board_views(CAMERA, BOARD, IMAGES, rng)
    paths, truths = [], []
    renderer = None
    for k, (rotation, translation) in enumerate(poses):
        path = FOLDER / f"board_{k:02d}.png"
        truths.append(CAMERA.project(BOARD.object_points() @ rotation.T + translation))
        if not path.exists():
            renderer = renderer or Renderer(CAMERA, supersample=2)
            image = renderer.render(BOARD, rotation, translation, blur_sigma_px=1.0,
                                    noise_std=2.0, rng=rng)
            cv2.imwrite(str(path), image)
        paths.append(path)
    return paths, truths


def rms(found: list[np.ndarray | None], truths: list[np.ndarray]) -> tuple[float, int]:
    """RMS corner error (px) and the number of images found. The 11 x 8 board looks the
    same turned by 180 degrees, so a detector may number its corners from either end."""
    errors = [min((np.linalg.norm(f - t, axis=1) for t in (truth, truth[::-1])),
                  key=lambda e: e.mean())
              for f, truth in zip(found, truths, strict=True) if f is not None]
    return float(np.sqrt(np.mean(np.concatenate(errors) ** 2))), len(errors)


def main() -> None:
    paths, truths = render_images()
    print(f"{len(paths)} images of {CAMERA.image_size[0]}x{CAMERA.image_size[1]}, "
          f"{BOARD.grid[0]}x{BOARD.grid[1]} chessboard, {os.cpu_count()} cores")

    start = time.perf_counter()
    for path in paths:
        cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    decode = time.perf_counter() - start

    tasks = [(str(p), BOARD, p.name) for p in paths]
    start = time.perf_counter()
    run_job(detect_files(tasks, workers=1))
    one_time = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as cache:
        start = time.perf_counter()
        ours = run_job(detect_files(tasks))
        ours_time = time.perf_counter() - start
        run_job(detect_files(tasks, cache_folder=cache))
        start = time.perf_counter()
        run_job(detect_files(tasks, cache_folder=cache))
        cached_time = time.perf_counter() - start
    ours_rms, ours_found = rms([d.points_px if d.found else None for d in ours], truths)

    start = time.perf_counter()
    plain = []
    for path in paths:
        gray = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
        ok, corners = cv2.findChessboardCornersSB(gray, BOARD.pattern_size)
        plain.append(corners.reshape(-1, 2) if ok else None)
    plain_time = time.perf_counter() - start
    plain_rms, plain_found = rms(plain, truths)

    n = len(paths)
    print(f"{'':34s}{'total s':>9s}{'ms/image':>10s}{'found':>7s}{'RMS px':>9s}")
    print(f"{'decode only (imread loop)':34s}{decode:9.2f}{1000 * decode / n:10.1f}")
    print(f"{'rotvis detection, one process':34s}{one_time:9.2f}{1000 * one_time / n:10.1f}")
    print(f"{'rotvis detection (pool)':34s}{ours_time:9.2f}{1000 * ours_time / n:10.1f}"
          f"{ours_found:7d}{ours_rms:9.4f}")
    print(f"{'rotvis detection, from cache':34s}{cached_time:9.2f}{1000 * cached_time / n:10.1f}")
    print(f"{'plain findChessboardCornersSB':34s}{plain_time:9.2f}{1000 * plain_time / n:10.1f}"
          f"{plain_found:7d}{plain_rms:9.4f}")
    print(f"one process each: rotvis / decode {one_time / decode:.2f}x (goal <= 1.5), "
          f"SB / rotvis {plain_time / one_time:.1f}x (goal >= 10); the pool takes "
          f"{ours_time / one_time:.2f} of one process's time")


if __name__ == "__main__":
    main()
