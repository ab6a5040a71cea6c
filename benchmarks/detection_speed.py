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
The ratios compare like with like: one process each; the last line gives decoding and
detection in one process in CPU seconds too (wall time says little on a shared machine).
Then the CPU time to decide that an image holds no board (`no_board`), at 1224 x 1025
and 4000 x 3000 px, for each kind of target, one process: noise, black, a lens cap (flat
dark with sensor noise), a cluttered photograph of ../shared/data with its board painted
over, a chessboard of another size, and the target turned nearly edge-on and turned to
show its back (a camera of the rig at a turntable reading where it cannot see the
board's face: most images of an axes sweep that find no board); beside the time to find
the target in an image that holds it (rendered by the twin). "!" marks a wrong answer,
"> 30" a search stopped after 30 CPU seconds.

Run: `make benchmark` (or .venv/bin/python benchmarks/detection_speed.py; `--no-board`:
that part alone).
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

    start, cpu_start = time.perf_counter(), time.process_time()
    for path in paths:
        cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    decode, decode_cpu = time.perf_counter() - start, time.process_time() - cpu_start

    tasks = [(str(p), BOARD, p.name) for p in paths]
    start, cpu_start = time.perf_counter(), time.process_time()
    run_job(detect_files(tasks, workers=1))
    one_time, one_cpu = time.perf_counter() - start, time.process_time() - cpu_start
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
    print(f"in CPU seconds (the machine may be shared): decode {1000 * decode_cpu / n:.1f} "
          f"ms/image, rotvis detection, one process {1000 * one_cpu / n:.1f} ms/image, "
          f"{one_cpu / decode_cpu:.2f}x decode")


NO_BOARD_TARGETS = {
    "chessboard 9x6": Target(kind="chessboard", grid=(9, 6), spacing_mm=25.0),
    "circles 7x7": Target(kind="circles", grid=(7, 7), spacing_mm=15.0, diameter_mm=7.5),
    "acircles 4x11": Target(kind="acircles", grid=(4, 11), spacing_mm=15.0, diameter_mm=7.5),
    "charuco 8x6": Target(kind="charuco", grid=(8, 6), spacing_mm=30.0, marker_mm=22.0,
                          dictionary="DICT_5X5_100"),
}
OTHER_BOARD = Target(kind="chessboard", grid=(11, 8), spacing_mm=20.0)  # no target's size
CLUTTER_PHOTO = Path("/work/shared/data/udacity-carnd-camera-cal/calibration2.jpg")


def no_board_scenes(width: int, height: int, target: Target, rng) -> dict[str, np.ndarray]:
    """Images of `width` x `height` px without `target`: noise, black, a lens cap (flat
    dark with sensor noise), a cluttered photograph with its board painted over (where
    ../shared/data is here), a chessboard of another size, `target` nearly edge-on and
    from behind (`turned_away`); and, for comparison, one with `target` in view (rendered by
    the twin)."""
    scenes = {"noise": rng.integers(0, 256, (height, width), dtype=np.uint8),
              "black": np.zeros((height, width), np.uint8),
              "lens cap": np.clip(rng.normal(6, 2, (height, width)), 0, 255).astype(np.uint8)}
    if CLUTTER_PHOTO.exists():
        photo = cv2.imread(str(CLUTTER_PHOTO), cv2.IMREAD_GRAYSCALE)
        ok, corners = cv2.findChessboardCorners(photo, (9, 6))
        if ok:  # the board's hull, grown by a square and a half, painted mid-grey
            hull = cv2.convexHull(corners.reshape(-1, 2))
            centre = hull.reshape(-1, 2).mean(axis=0)
            grown = centre + 1.6 * (hull.reshape(-1, 2) - centre)
            cv2.fillConvexPoly(photo, grown.astype(np.int32), int(np.median(photo)))
            scenes["clutter"] = cv2.resize(photo, (width, height), interpolation=cv2.INTER_AREA)
    camera = CameraModel(np.array([[1.2 * width, 0, width / 2 - 0.5],
                                   [0, 1.2 * width, height / 2 - 0.5], [0, 0, 1]]),
                         np.zeros(5), (width, height))
    renderer = Renderer(camera, supersample=1)
    for name, board in (("other chessboard", OTHER_BOARD), ("with its board", target)):
        rotation, translation = board_views(camera, board, 1, rng)[0]
        scenes[name] = renderer.render(board, rotation, translation, blur_sigma_px=0.6,
                                       noise_std=1.5, rng=rng)
    for name, degrees in (("edge-on", 89.5), ("from behind", 180.0)):
        scenes[name] = renderer.render(target, *turned_away(camera, target, degrees),
                                       blur_sigma_px=0.6, noise_std=1.5, rng=rng)
    return scenes


def turned_away(camera: CameraModel, board: Target, degrees: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """A pose (board to camera, mm) of `board` centred on the optical axis, at the distance
    where it would span half the image's width face-on, turned by `degrees` about its own
    y axis from facing the camera: as a camera of a rig sees it at a turntable reading
    where it cannot see the board's face (89.5 degrees: nearly edge-on; 180: its back,
    blank paper)."""
    points = board.object_points()
    centre = points.mean(axis=0)
    width_mm = np.ptp(points[:, 0]) + 2 * board.spacing_mm
    distance = camera.camera_matrix[0, 0] * width_mm / (0.5 * camera.image_size[0])
    a = np.radians(degrees)
    rotation = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    return rotation, np.array([0.0, 0.0, distance]) - rotation @ centre


MOST_CPU_S = 30  # a search still going after this is stopped and shown as "> 30"


def _timed(gray: np.ndarray, target: Target, answer) -> None:
    """In a child process: the CPU seconds of detect_target on `gray` and whether it
    found the target, sent on `answer`; the process is stopped at MOST_CPU_S."""
    import resource

    from core.detection.points import NotFound, detect_target

    resource.setrlimit(resource.RLIMIT_CPU, (MOST_CPU_S, MOST_CPU_S + 1))
    start = time.process_time()
    try:
        detect_target(gray, target)
        found = True
    except NotFound:
        found = False
    answer.send((time.process_time() - start, found))


def no_board() -> None:
    """CPU seconds to find no board, per image size, target and scene, beside one with
    the board in view; each in a child process (one at a time), stopped at MOST_CPU_S."""
    import multiprocessing

    context = multiprocessing.get_context("fork")
    rng = np.random.default_rng(31)
    for width, height in ((1224, 1025), (4000, 3000)):
        for name, target in NO_BOARD_TARGETS.items():
            scenes = no_board_scenes(width, height, target, rng)
            if name == next(iter(NO_BOARD_TARGETS)) and width == 1224:
                print(f"{'CPU s, no board':26s}" + "".join(f"{s:>17s}" for s in scenes))
            cells = []
            for scene, gray in scenes.items():
                receiving, sending = context.Pipe(duplex=False)
                child = context.Process(target=_timed, args=(gray, target, sending))
                child.start()
                child.join()
                if not receiving.poll():
                    cells.append(f"> {MOST_CPU_S}")
                    continue
                seconds, found = receiving.recv()
                mark = "found" if found else "-"
                if found != (scene == "with its board"):
                    mark += "!"  # a board where there is none, or none found where it is
                cells.append(f"{seconds:.2f} {mark:6s}")
            print(f"{f'{width}x{height} {name}':26s}" + "".join(f"{c:>17s}" for c in cells),
                  flush=True)


if __name__ == "__main__":
    if "--no-board" not in sys.argv[1:]:
        main()
    no_board()
