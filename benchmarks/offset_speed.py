"""Speed and memory of the offset step's joint fit against the sweep's frame count.

The twin's offset geometry (seed 000's rig: the main camera 82 mm off the pan axis, the
11 x 8 board at 850 mm), its corners projected (no rendering: the fit alone is timed)
with 0.02 px of noise and readings with 0.003 deg, over -10..10 deg in 34, 100 and 400
frames. Prints, per frame count, the seconds of `joint_fit` (one process) and its peak
memory (tracemalloc), and the distance's error over its sigma. Goal: no faster than
linear growth, 400 frames in under 20 s.

Run: .venv/bin/python benchmarks/offset_speed.py
"""

from __future__ import annotations

import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.procedures.offset import OffsetView, joint_fit  # noqa: E402
from core.twin.rig import default_rig  # noqa: E402

FRAMES = (34, 100, 400)
NOISE_PX = 0.02
READING_NOISE_DEG = 0.003


def sweep(frames: int, rng: np.random.Generator):
    """The main camera, the wall board and `frames` projected views over -10..10 deg."""
    rig = default_rig()
    camera = rig.cameras["main"].model
    placed = rig.targets["wall"]
    wall = rig.board_in_world("wall")
    axis = rig.turntable.pan
    views = []
    for k, reading in enumerate(np.linspace(-10.0, 10.0, frames)):
        true = reading + rng.normal(0.0, READING_NOISE_DEG)
        in_camera = rig.board_in_camera("main", wall, true, 0.0)
        points = camera.project(in_camera.apply(placed.target.object_points()))
        views.append(OffsetView(f"f{k}", float(reading), np.arange(len(points)),
                                points + rng.normal(0.0, NOISE_PX, points.shape)))
    return camera, placed.target, views, float(np.linalg.norm(axis.foot(np.zeros(3))))


def main() -> None:
    print(f"{'frames':>7s} {'seconds':>8s} {'per frame ms':>13s} {'peak MB':>8s} "
          f"{'error / sigma':>14s}")
    for frames in FRAMES:
        camera, target, views, true_mm = sweep(frames, np.random.default_rng(frames))
        tracemalloc.start()
        start = time.perf_counter()
        fit = joint_fit(camera, target, views)
        seconds = time.perf_counter() - start
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        z = (fit.distance_mm - true_mm) / fit.distance_std_mm
        print(f"{frames:7d} {seconds:8.2f} {1000 * seconds / frames:13.1f} {peak:8.0f} "
              f"{z:14.2f}")


if __name__ == "__main__":
    main()
