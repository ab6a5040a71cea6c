"""How far apart rotvis and plain OpenCV may be on a set where rotvis is right: seeded twins
of opencv-chessboard-left, each against its truth.

`tests/test_real_photographs.py` holds rotvis to the best of plain OpenCV's pipelines on
each real set: within one of rotvis's sigmas. On two sets it is not (fx 1.23 sigma from
findChessboardCorners + cornerSubPix 5x5 on opencv-chessboard-left). Without the truth
it cannot be told which detector is off; the twin has it. Each seeded set here is
rendered like that set: 13 views of a 9 x 6 chessboard on a 640 x 480 camera of
fx 536 px with barrel distortion, the squares 20 to 30 px wide, Gaussian blur, sensor
noise and JPEG at quality 90 (the real photographs are JPEG). Each is calibrated by
`rotvis intrinsics` and by plain OpenCV's pipelines (`real_photographs.measure`).

Printed per set: rotvis's fx and fy less the truth, and each pipeline's, all in the
sigmas rotvis prints; rotvis less the best pipeline in those sigmas (what the
real-photograph test measures); the RMS of rotvis and of the best. Then over all sets:
the error over sigma RMS of rotvis and of each pipeline, the RMS of rotvis less the
best, and in how many sets that is over one sigma.

Run: .venv/bin/python benchmarks/opencv_agreement.py [--sets 20] [--noise 12]
(about 5 s a set on 2 cores).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.real_photographs import LEFT, best_reference, measure  # noqa: E402
from core.geometry.camera import CameraModel  # noqa: E402
from core.geometry.targets import Target  # noqa: E402
from core.twin.photographic import encode_jpeg  # noqa: E402
from core.twin.poses import board_views  # noqa: E402
from core.twin.render import Renderer  # noqa: E402

# Near what rotvis finds for opencv-chessboard-left's camera
CAMERA = CameraModel(np.array([[536.0, 0, 342.0], [0, 536.0, 235.0], [0, 0, 1]]),
                     np.array([-0.27, 0.05, 0.001, -0.0003, 0.05]), (640, 480))
BOARD_MM = 25.0  # a square: the views then show squares of 20 to 30 px, as the set does
VIEWS = 13
BLUR_PX = 1.2
JPEG_QUALITY = 90


def render_set(folder: Path, seed: int, noise: float) -> list[Path]:
    """The seeded set's JPEG images in `folder`."""
    target = Target.from_spec({**LEFT, "spacing_mm": BOARD_MM}, "board")
    rng = np.random.default_rng(seed)
    renderer = Renderer(CAMERA, supersample=2)
    paths = []
    for k, pose in enumerate(board_views(CAMERA, target, VIEWS, rng)):
        image = renderer.render(target, *pose, blur_sigma_px=BLUR_PX, noise_std=noise, rng=rng)
        path = folder / f"left{k:02d}.jpg"
        path.write_bytes(encode_jpeg(image, JPEG_QUALITY))
        paths.append(path)
    return paths


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sets", type=int, default=20, help="seeded sets (seeds 0 to N-1)")
    parser.add_argument("--noise", type=float, default=12.0,
                        help="sensor noise, grey levels (12: OpenCV's RMS near the real set's)")
    args = parser.parse_args()
    truth = CAMERA.camera_matrix[[0, 1], [0, 1]]
    print("| seed | rotvis less truth, σ (fx, fy) | each pipeline less truth, rotvis σ "
          "(fx, fy; * the best) | rotvis less the best, σ | RMS rotvis / best px |")
    print("|---|---|---|---|---|")
    errors: dict[str, list[np.ndarray]] = {}
    apart = []
    for seed in range(args.sets):
        with tempfile.TemporaryDirectory() as folder:
            images = render_set(Path(folder), seed, args.noise)
            camera, references = measure(images, {**LEFT, "spacing_mm": BOARD_MM})
        best = best_reference(references)
        sigma = np.array(camera["focal_std_px"])
        mine = np.array(camera["camera_matrix"])[[0, 1], [0, 1]]
        errors.setdefault("rotvis", []).append((mine - truth) / sigma)
        cells = []
        for r in references:
            theirs = r.camera_matrix[[0, 1], [0, 1]]
            errors.setdefault(r.name, []).append((theirs - truth) / sigma)
            cells.append(f"{'*' if r is best else ''}{r.name} {errors[r.name][-1][0]:+.2f}, "
                         f"{errors[r.name][-1][1]:+.2f}")
        apart.append((mine - best.camera_matrix[[0, 1], [0, 1]]) / sigma)
        print(f"| {seed} | {errors['rotvis'][-1][0]:+.2f}, {errors['rotvis'][-1][1]:+.2f} | "
              f"{'; '.join(cells)} | {apart[-1][0]:+.2f}, {apart[-1][1]:+.2f} | "
              f"{camera['rms_px']:.3f} / {best.rms_px:.3f} |", flush=True)
    print(f"\nover {args.sets} sets, error over rotvis's sigma RMS (fx, fy):")
    for name, values in errors.items():
        rms = np.sqrt(np.mean(np.square(values), axis=0))
        print(f"  {name}: {rms[0]:.2f}, {rms[1]:.2f}")
    rms = np.sqrt(np.mean(np.square(apart), axis=0))
    over = np.mean(np.abs(apart) > 1.0, axis=0)
    print(f"  rotvis less the best pipeline: {rms[0]:.2f}, {rms[1]:.2f}; over one sigma in "
          f"{over[0]:.0%} (fx) and {over[1]:.0%} (fy) of the sets")


if __name__ == "__main__":
    main()
