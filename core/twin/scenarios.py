"""Synthetic image sets from the digital twin (`rotvis simulate`).

Each scenario writes images, `imageset.yaml` and `truth.yaml` (the keys of
calibration.yaml filled with the true values, plus the truth of every frame) into
a folder, from a seed, so that any procedure can be checked against its truth.
The manifest records that the set is simulated.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from core.camera import CameraModel
from core.errors import InputError
from core.files import dump_yaml, write_atomically, write_with
from core.imageset import CameraEntry, Frame, ImageSet
from core.jobs import Job, Progress
from core.targets import Target


@dataclass(frozen=True)
class Scenario:
    description: str
    run: Callable[[Path, int], Job[Path]]


# The main camera of seed 000's rig: f = 1763 px on a 1224 x 1025 sensor, mild distortion.
MAIN_CAMERA = CameraModel(np.array([[1763.25, 0, 629.74], [0, 1764.13, 489.04], [0, 0, 1]]),
                          np.array([-0.0476, 0.2805, -0.0015, 0.0016, 0.0]), (1224, 1025))
BOARD = Target(kind="chessboard", grid=(11, 8), spacing_mm=15.0)  # seed 000's board


def _intrinsics(folder: Path, seed: int, views: int = 15) -> Job[Path]:
    """The main camera sees the board in `views` poses an operator would take."""
    from core.twin.poses import board_views
    from core.twin.render import Renderer

    rng = np.random.default_rng(seed)
    poses = board_views(MAIN_CAMERA, BOARD, views, rng)
    renderer = Renderer(MAIN_CAMERA, supersample=3)
    (folder / "img").mkdir(parents=True, exist_ok=True)
    frames, frame_truth = [], []
    yield Progress("rendering", 0, views)
    for k, (rotation, translation) in enumerate(poses):
        image = renderer.render(BOARD, rotation, translation, blur_sigma_px=0.6, noise_std=1.5,
                                rng=rng)
        name = f"img/main_int_{k:03d}.png"
        _write_png(folder / name, image)
        frames.append(Frame(image=name, camera="main", target="board", role="intrinsics"))
        frame_truth.append({"image": name, "board_in_camera": {"R": rotation, "t": translation}})
        yield Progress("rendering", k + 1, views, name)
    truth = {"rotvis_calibration": 1, "cameras": {"main": _camera_truth(MAIN_CAMERA)},
             "frames": frame_truth}
    return _finish(folder, "intrinsics", seed, {"board": BOARD}, ["main"], frames, truth)


SCENARIOS: dict[str, Scenario] = {
    "intrinsics": Scenario("the main camera sees a chessboard in 15 poses (Zhang's method)",
                           _intrinsics),
}


def simulate(name: str, folder: str | os.PathLike, seed: int = 0) -> Job[Path]:
    """Write scenario `name` into `folder` (created if needed); returns the manifest path."""
    if name not in SCENARIOS:
        raise InputError(f"unknown scenario {name!r} (known: {', '.join(SCENARIOS)})")
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the folder ({exc.strerror})", str(folder)) from None
    return (yield from SCENARIOS[name].run(folder, seed))


def _camera_truth(camera: CameraModel) -> dict:
    return {"image_size": list(camera.image_size), "camera_matrix": camera.camera_matrix,
            "dist_coeffs": camera.dist_coeffs}


def _write_png(path: Path, image: np.ndarray) -> None:
    import cv2

    def encode(tmp: str) -> None:
        if not cv2.imwrite(tmp, image):
            raise OSError(f"cannot write {path}")

    write_with(path, encode)


def _finish(folder: Path, scenario: str, seed: int, targets: dict[str, Target],
            cameras: list[str], frames: list[Frame], truth: dict) -> Path:
    write_atomically(folder / "truth.yaml", dump_yaml(truth))
    imageset = ImageSet(folder=folder, targets=targets,
                        cameras={name: CameraEntry() for name in cameras}, frames=frames,
                        extra={"simulated": {"scenario": scenario, "seed": seed}})
    return imageset.save()
