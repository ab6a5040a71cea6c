"""The live intrinsics capture's budget (`core.planning.intrinsics_views`) against what
calibrating its views gives, on the twin's main camera with projected views (white
corner noise, `--noise-px`, 0.02 by default):

1. Promise: for each seed, VIEWS views drawn as the twin's operator holds them; the σ of
   fx and fy that the budget predicts from the views alone (their quick calibration)
   against the σ the joint adjustment writes for them, and the error against the truth:
   per figure the RMS of written over predicted, the share of written σ over the
   budget's "at most 19 times in 20" (5 % when honest) and the RMS of error over the
   written σ.
2. Guidance: from four views, views added one at a time until the focal lengths' σ (as
   written at most 19 times in 20) is within `--limit-ppm`: the view the budget asks for
   each time (the board held at its pose, seen by the true camera), against a pose drawn
   at random as an operator would hold it. Per seed, the views each needed (at most 40).

Run: .venv/bin/python benchmarks/live_budget.py [--seeds 20] [--views 10]
[--limit-ppm 150] [--noise-px 0.02] (under a minute: 1 at a second a seed, 2 on six
seeds at most).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from core.calibration.cameras import CameraIntrinsics  # noqa: E402
from core.calibration.document import Calibration  # noqa: E402
from core.calibration.provenance import Provenance  # noqa: E402
from core.planning.intrinsics_views import (  # noqa: E402
    LEAST_VIEWS,
    advise,
    predict_views,
    quick_model,
)
from core.planning.prediction import written  # noqa: E402
from core.planning.sigmas import sigmas  # noqa: E402
from core.procedures.adjustment.assembly import assemble  # noqa: E402
from core.procedures.adjustment.covariance import covariance  # noqa: E402
from core.procedures.adjustment.figures import JointFigures  # noqa: E402
from core.procedures.adjustment.solver import adjust  # noqa: E402
from core.twin.poses import board_views  # noqa: E402
from core.twin.rig import default_rig  # noqa: E402
from core.twin.scenarios import CALIBRATION_BOARD as BOARD  # noqa: E402

MOST_VIEWS = 40


def drawn(model, count: int, rng, noise_px: float) -> list[np.ndarray]:
    return [model.project(BOARD.object_points() @ rotation.T + translation)
            + rng.normal(0.0, noise_px, (BOARD.point_count, 2))
            for rotation, translation in board_views(model, BOARD, count, rng)]


def calibrated_sigmas(views: list[np.ndarray]):
    """The σ the joint adjustment writes for the views, from their quick calibration."""
    model, noise = quick_model(BOARD, views, default_rig().cameras["main"].model.image_size)
    prediction = predict_views("main", model, BOARD, views, noise)
    imageset = prediction.figures.assembled.imageset
    frames = list(prediction.figures.assembled.frames.values())
    used = list(zip(frames, [_detection(f, v, model) for f, v in zip(frames, views,
                                                                      strict=True)],
                    strict=True))
    start = Calibration().with_results([CameraIntrinsics(
        name="main", model=model, provenance=Provenance.new("benchmark", simulated=True))])
    assembled = assemble(imageset, used, start, {"cameras.main"})
    solution = adjust(assembled.problem, assembled.start)
    figures = JointFigures(assembled, solution.state, covariance(assembled.problem, solution))
    return prediction, written(start, {"cameras.main"}, figures, solution, used)


def _detection(frame, points, model):
    from core.detection.images import Detection

    return Detection(frame.image, True, image_size=tuple(model.image_size),
                     points_px=points, ids=np.arange(len(points)))


def promise(seeds: int, views: int, noise_px: float) -> None:
    truth = default_rig().cameras["main"].model.camera_matrix
    ratio, over, z = {"fx": [], "fy": []}, [], {"fx": [], "fy": []}
    for seed in range(seeds):
        taken = drawn(default_rig().cameras["main"].model, views,
                      np.random.default_rng(seed), noise_px)
        prediction, calibration = calibrated_sigmas(taken)
        achieved = sigmas(calibration)
        k = calibration.cameras["main"].model.camera_matrix
        for axis, place in (("fx", (0, 0)), ("fy", (1, 1))):
            name = f"intrinsics.main.{axis}"
            ratio[axis].append(achieved[name].value / prediction.sigmas[name].value)
            over.append(achieved[name].value > prediction.written_at_most(name))
            z[axis].append((k[place] - truth[place]) / achieved[name].value)
    print(f"\n1. {views} views, {noise_px} px, {seeds} seeds: the budget's σ against the "
          "calibration's")
    print(f"{'figure':<8s} {'written/predicted RMS':>22s} {'error/written RMS':>18s}")
    for axis in ("fx", "fy"):
        print(f"{axis:<8s} {np.sqrt(np.mean(np.square(ratio[axis]))):22.3f} "
              f"{np.sqrt(np.mean(np.square(z[axis]))):18.2f}")
    print(f"written over the budget's 19-in-20: {100 * np.mean(over):.1f} % (5 % honest)")


def guidance(seeds: int, limit_ppm: float, noise_px: float) -> None:
    model = default_rig().cameras["main"].model
    counts = {"asked": [], "random": []}
    for seed in range(seeds):
        rng = np.random.default_rng(seed)
        first = drawn(model, LEAST_VIEWS, rng, noise_px)
        for way in counts:
            views, extra = list(first), np.random.default_rng([seed, 1])
            while len(views) < MOST_VIEWS:
                advice = advise("main", BOARD, views, model.image_size, limit_ppm, seed)
                if advice.met:
                    break
                if way == "asked":  # the board held at the pose asked, seen by the camera
                    points = model.project(advice.next_pose.apply(BOARD.object_points()))
                    views.append(points + extra.normal(0.0, noise_px, points.shape))
                else:
                    views += drawn(model, 1, extra, noise_px)
            counts[way].append(len(views))
    print(f"\n2. views until the focal lengths' σ is within {limit_ppm:g} ppm (19 times "
          f"in 20), {seeds} seeds, at most {MOST_VIEWS}")
    for way, values in counts.items():
        print(f"{way:<8s} mean {np.mean(values):5.1f}  median {np.median(values):4.0f}  "
              f"({', '.join(str(v) for v in values)})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--views", type=int, default=10)
    parser.add_argument("--limit-ppm", type=float, default=150.0)
    parser.add_argument("--noise-px", type=float, default=0.02)
    args = parser.parse_args()
    promise(args.seeds, args.views, args.noise_px)
    guidance(min(args.seeds, 6), args.limit_ppm, args.noise_px)


if __name__ == "__main__":
    main()
