"""Time and peak memory of the joint adjustment (the stage after the steps, with the
detections cached), on the twin's `full` set and on the same rig with denser pan sweeps.

The `full` set (seed 1, 252 images) is rendered and calibrated once (its detections are
cached); its joint adjustment is then timed alone. For the denser sweeps, the pan sweep's
frames are replaced by frames every 2.5, 1.25 and 0.6 degrees (about 250, 500 and 1000
frames in all), whose corners are the board's projection through the calibrated rig
plus 0.02 px of noise (rendering a thousand images would time the renderer, not the
adjustment). Each size runs in its own process, so that its peak resident memory is its
own.

Run: .venv/bin/python benchmarks/joint_speed.py (about 5 minutes on 2 cores, the first
time: rendering and detection of `full`).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.joint_accuracy import FOLDER, full_set  # noqa: E402
from core.detection.images import Detection  # noqa: E402
from core.formats.imageset import Frame, load_imageset  # noqa: E402
from core.jobs import run_job  # noqa: E402
from core.pipeline.batch import run_batch  # noqa: E402
from core.pipeline.context import RunOptions, StepContext  # noqa: E402
from core.pipeline.step import StepResult  # noqa: E402

STEPS_DEG = (None, 2.5, 1.25, 0.6)  # None: the set as rendered
NOISE_PX = 0.02
MARGIN_PX = 10.0
SEEN_WITHIN_DEG = 5.0


def denser(report, imageset, step_deg: float, rng) -> list[tuple[Frame, Detection]]:
    """The frames the steps used, with the pan sweep's replaced by synthetic frames every
    `step_deg` degrees (each auxiliary camera that sees the whole board, facing it)."""
    from core.procedures.adjustment.assembly import (
        PAN,
        REFERENCE,
        TILT,
        TURNTABLE_BOARD,
        assemble,
        intrinsics_key,
        pose_key,
    )
    from core.procedures.adjustment.links import Placed, Seen, Turned

    used = [pair for result in report.steps.values() for pair in result.used]
    computed = {s.address for result in report.steps.values() for s in result.sections}
    state = assemble(imageset, used, report.calibration, computed).start
    kept = [(f, d) for f, d in used if f.role != "axis-pan"]
    board_name = next(f.target for f, _ in used if f.role == "axis-pan")
    target = imageset.targets[board_name]
    objects = target.object_points()
    cameras = sorted({f.camera for f, _ in used if f.role == "axis-pan"})
    seen = {c: [f for f, _ in used if f.role == "axis-pan" and f.camera == c] for c in cameras}
    shot = 10 ** 6
    for pan in np.arange(-180.0, 180.0, step_deg):
        shot += 1
        for camera in cameras:
            links = [Placed(TURNTABLE_BOARD), Turned(TILT, 0.0), Turned(PAN, float(pan))]
            if camera != REFERENCE:
                links.append(Seen(pose_key(camera)))
            points = objects
            for link in links:
                points = link.apply(points, state)
            model = state[intrinsics_key(camera)].model
            if not any(abs(pan - f.pan_deg) <= SEEN_WITHIN_DEG for f in seen[camera]):
                continue  # facing away: the rendered sweep has no frame of it near here
            pixels = model.project(points)
            width, height = model.image_size
            if (pixels.min(axis=0) < MARGIN_PX).any() or pixels[:, 0].max() > width - \
                    MARGIN_PX or pixels[:, 1].max() > height - MARGIN_PX:
                continue
            image = f"synthetic/pan_{pan:+08.3f}_{camera}.png"
            kept.append((Frame(image, camera, board_name, "axis-pan", shot, float(pan), 0.0),
                         Detection(image, True, image_size=model.image_size,
                                   points_px=pixels + rng.normal(0, NOISE_PX, pixels.shape),
                                   ids=np.arange(len(objects)))))
    return kept


def measure(step_deg: float | None) -> dict:
    """One size, in this process: frames, seconds and peak resident memory (MB)."""
    from core.pipeline.joint import adjust_jointly

    folder = full_set(1)
    imageset = load_imageset(folder / "imageset.yaml")
    options = RunOptions(cache_folder=str(FOLDER / "cache"), sequential=True)
    report = run_job(run_batch(imageset, options=options))
    used = [pair for result in report.steps.values() for pair in result.used]
    if step_deg is not None:
        used = denser(report, imageset, step_deg, np.random.default_rng(1))
    sections = [s for result in report.steps.values() for s in result.sections]
    results = {"all": StepResult(sections, used=used)}
    context = StepContext(imageset, sections[0].provenance.image_set, options)
    start = time.perf_counter()
    run_job(adjust_jointly(context, results, report.calibration))
    seconds = time.perf_counter() - start
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {"frames": len(used), "seconds": seconds, "peak_mb": peak_mb}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--one", help=argparse.SUPPRESS)  # a size, in a child process
    args = parser.parse_args()
    if args.one is not None:
        print(json.dumps(measure(None if args.one == "full" else float(args.one))))
        return
    full_set(1)
    print(f"{'pan sweep':>16} {'frames':>7} {'seconds':>8} {'peak MB':>8} {'s/frame':>8}")
    for step in STEPS_DEG:
        done = subprocess.run([sys.executable, __file__, "--one",
                               "full" if step is None else str(step)],
                              capture_output=True, text=True, check=True)
        figures = json.loads(done.stdout.strip().splitlines()[-1])
        label = "as rendered" if step is None else f"every {step:g}°"
        print(f"{label:>16} {figures['frames']:7d} {figures['seconds']:8.1f} "
              f"{figures['peak_mb']:8.0f} {figures['seconds'] / figures['frames']:8.3f}",
              flush=True)


if __name__ == "__main__":
    main()
