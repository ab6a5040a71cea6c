"""Detection on every frame of the twin's `full` set against the truth.

Renders the `full` scenario (seed 1, once, kept in build/bench-joint/seed1, as
benchmarks/joint_accuracy.py does), detects every frame's target and compares each point
with its true projection (for dots, the projection of the dot's ellipse centre, which is
where an unbiased detector finds it). Prints, per role and camera kind, the frames found
and the RMS and largest point error.

Run: .venv/bin/python benchmarks/full_detection.py (a minute with the set rendered)
"""

from __future__ import annotations

import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.joint_accuracy import FOLDER, full_set  # noqa: E402
from core.detection.images import detect_files  # noqa: E402
from core.formats.imageset import load_imageset  # noqa: E402
from core.geometry.circle_bias import ellipse_centre_bias_px  # noqa: E402
from core.geometry.kinematics import Pose  # noqa: E402
from core.jobs import run_job  # noqa: E402
from core.twin.truth import load_truth  # noqa: E402


def main() -> None:
    folder = full_set(1)
    imageset = load_imageset(folder / "imageset.yaml")
    truth = load_truth(folder).calibration
    poses = {f["image"]: f["board_in_camera"] for f in truth.extra["frames"]}
    tasks = [(str(imageset.path_of(f.image)), imageset.targets[f.target], f.image)
             for f in imageset.frames]
    detections = run_job(detect_files(tasks, cache_folder=str(FOLDER / "cache")))
    errors, frames, found = defaultdict(list), defaultdict(int), defaultdict(int)
    for frame, detection in zip(imageset.frames, detections, strict=True):
        key = (frame.role, "main" if frame.camera == "main" else "aux")
        frames[key] += 1
        if not detection.found:
            continue
        found[key] += 1
        target = imageset.targets[frame.target]
        model = truth.cameras[frame.camera].model
        pose = Pose(poses[frame.image]["R"], poses[frame.image]["t"])
        objects = target.object_points()[detection.ids]
        projected = model.project(pose.apply(objects))
        if target.kind in ("circles", "acircles"):
            projected = projected + ellipse_centre_bias_px(
                model.camera_matrix, pose.R, pose.t, objects[:, :2], target.dot_diameter_mm / 2)
        errors[key].append(np.linalg.norm(detection.points_px - projected, axis=1))
    print(f"{'role':<15s}{'camera':<7s}{'found':>10s}{'RMS px':>9s}{'largest px':>12s}")
    for key in sorted(frames):
        every = np.concatenate(errors[key]) if errors[key] else np.zeros(1)
        print(f"{key[0]:<15s}{key[1]:<7s}{found[key]:>5d}/{frames[key]:<4d}"
              f"{np.sqrt(np.mean(every ** 2)):9.4f}{every.max():12.4f}")
    total = np.concatenate([e for v in errors.values() for e in v])
    print(f"all: {sum(found.values())} of {sum(frames.values())} frames found, largest error "
          f"{total.max():.4f} px")


if __name__ == "__main__":
    main()
