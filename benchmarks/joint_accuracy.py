"""Honesty and accuracy of the joint adjustment against the sequential chain, on the
twin's `full` scenario (every role; the intrinsics calibrated from the set's own frames).

For each seed the set is calibrated twice, by `rotvis batch` (the joint adjustment) and
by `rotvis batch --sequential`, and every reported figure is compared with the twin's
truth. Printed side by side, per class of figure over all seeds:
- the RMS of error over reported σ (0.8 to 1.25 when honest) and the largest |error|/σ
  (at most 3.5): each intrinsic (fx, fy, cx, cy of every camera), the rig's and the
  registration's rotation (per axis of the rotation vector) and translation (per axis),
  the axes' direction and position in aux1 and in main (the angle or distance over its
  total σ, sqrt of the trace), the offset's distance and move (per axis), the distance
  and the move left after the move, and the positions (per coordinate);
- the share of position coordinates within 2σ (90 to 99 %);
- the accuracy goals: the rig's largest rotation and translation error over the seeds
  (0.05°, 0.1 mm), the positions' mean and largest error (0.07 mm, 0.2 mm);
- the RMS error of the axes, offset and positions over the Cramér–Rao bound of the joint
  problem (the inverse of its information at the solution, with the noises estimated;
  at most 1.2);
- the errors that repeat on every seed: the seeds share the rig's nominal geometry, so
  an error that the detector makes alike on every seed is a bias of the estimate, which
  no bound and no σ of one set can see. Per group of signed figures (each camera's
  intrinsics, the rig's and the registration's translation, each axis's direction and
  position in main across it, the offset, the positions' coordinates): the share
  of the figures' mean square error that their biases make (the mean over the seeds,
  squared, less its own noise), and the figure whose mean is the most standard errors
  from zero (t).

With --true-corners SIGMA_PX every detected chessboard corner is replaced by its true
projection (the twin's board poses and intrinsics) plus white noise of SIGMA_PX per
coordinate, the dots kept as detected: what is left over then is not the corners'.

Run: .venv/bin/python benchmarks/joint_accuracy.py [--seeds N] [--true-corners SIGMA_PX]
(about 3 minutes a seed on 2 cores, the first time: rendering and detection; the sets
and detections are kept in build/bench-joint).
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from contextlib import contextmanager, nullcontext
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.calibration.document import Calibration  # noqa: E402
from core.formats.imageset import load_imageset  # noqa: E402
from core.geometry.kinematics import Pose  # noqa: E402
from core.geometry.rotations import rotation_vector  # noqa: E402
from core.jobs import run_job  # noqa: E402
from core.pipeline.batch import run_batch  # noqa: E402
from core.pipeline.context import RunOptions  # noqa: E402
from core.procedures.axes import direction_error_deg, position_error_mm  # noqa: E402
from core.twin.scenarios import simulate  # noqa: E402
from core.twin.truth import AFTER_MOVE_KEY, load_truth  # noqa: E402

FOLDER = Path(__file__).resolve().parents[1] / "build" / "bench-joint"
INTRINSICS = ("fx", "fy", "cx", "cy")


@contextmanager
def true_corners(sigma_px: float):
    """While inside, the steps' detections of chessboards are their corners' true
    projections plus white noise of `sigma_px` (seeded by the set's and the image's
    names: the seeds' sets name their images alike)."""
    import core.pipeline.frames as frames

    detect_files, truths = frames.detect_files, {}

    def projected(tasks, **options):
        detections = yield from detect_files(tasks, **options)
        out = []
        for (path, target, image), detection in zip(tasks, detections, strict=True):
            folder = Path(path).parents[len(Path(image).parts) - 1]
            if folder not in truths:
                truth = load_truth(folder).calibration
                cameras = {f.image: f.camera for f in
                           load_imageset(folder / "imageset.yaml").frames}
                truths[folder] = (truth, {f["image"]: f for f in truth.extra["frames"]},
                                  cameras)
            truth, poses, cameras = truths[folder]
            if detection.found and target.kind == "chessboard" and image in poses:
                uv = true_pixels(truth, poses[image], cameras[image],
                                 target.object_points()[detection.ids])
                rng = np.random.default_rng(list(f"{folder.name}/{image}".encode()))
                detection = replace(detection, points_px=uv + rng.normal(0, sigma_px, uv.shape))
            out.append(detection)
        return out

    frames.detect_files = projected
    try:
        yield
    finally:
        frames.detect_files = detect_files


def true_pixels(truth: Calibration, frame: dict, camera: str, points: np.ndarray
                ) -> np.ndarray:
    """The true projections (N, 2, px) of a target's `points` (N, 3, mm) in one image:
    `frame` its entry of the twin's truth (the board's pose in the camera), through
    camera `camera`'s true intrinsics."""
    pose = frame["board_in_camera"]
    return truth.cameras[camera].model.project(Pose(pose["R"], pose["t"]).apply(points))


def full_set(seed: int) -> Path:
    folder = FOLDER / f"seed{seed}"
    if not (folder / "truth.yaml").exists():
        run_job(simulate("full", folder, seed=seed))
    return folder


def calibrated(folder: Path, sequential: bool):
    options = RunOptions(cache_folder=str(FOLDER / "cache"), sequential=sequential,
                         by="benchmarks/joint_accuracy.py")
    return run_job(run_batch(load_imageset(folder / "imageset.yaml"), options=options))


def _placed(calibration: Calibration, truth: Calibration) -> list[tuple[str, object, object]]:
    """(label, found pose, true pose) of every rig camera ("rig aux2") and of the
    registration ("registration")."""
    placed = [(f"rig {n}", p, truth.rig.cameras[n]) for n, p in calibration.rig.cameras.items()]
    placed.append(("registration", calibration.registration.main, truth.registration.main))
    return placed


def ratios(calibration: Calibration, truth: Calibration, after_move_mm: float | None
           ) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
    """{class: [error / σ]} and {goal: [error]} of one calibration against the truth."""
    z, errors = defaultdict(list), defaultdict(list)
    for name, camera in calibration.cameras.items():
        true = truth.cameras[name].model.camera_matrix
        k = camera.model.camera_matrix
        stds = (*camera.focal_std_px, *camera.principal_point_std_px)
        for label, (i, j), std in zip(INTRINSICS, ((0, 0), (1, 1), (0, 2), (1, 2)), stds,
                                      strict=True):
            z[f"intrinsics {label}"].append((k[i, j] - true[i, j]) / std)
    for label, found, real in _placed(calibration, truth):
        turn = rotation_vector(found.pose.R @ real.pose.R.T)
        shift = found.pose.t - real.pose.t
        std = np.sqrt(np.diag(found.covariance))
        kind = "rig" if label.startswith("rig") else "registration"
        z[f"{kind} rotation"] += list(turn / std[:3])
        z[f"{kind} translation"] += list(shift / std[3:])
        if kind == "rig":
            errors["rig rotation deg"].append(float(np.degrees(np.linalg.norm(turn))))
            errors["rig translation mm"].append(float(np.linalg.norm(shift)))
    table, real_table = calibration.turntable, truth.turntable
    into_aux1 = truth.registration.main.pose
    for frame, axes in (("main", table.axes), ("aux1", table.in_reference)):
        for name in ("pan", "tilt"):
            found = getattr(axes, name)
            real = getattr(real_table.axes, name).axis
            real = real if frame == "main" else real.moved(into_aux1)
            z[f"{name} direction in {frame}"].append(
                direction_error_deg(found.axis, real) / found.direction_std_deg)
            z[f"{name} position in {frame}"].append(
                position_error_mm(found.axis, real) / found.point_std_mm)
            errors[f"{name} direction in {frame} deg"].append(
                direction_error_deg(found.axis, real))
            errors[f"{name} position in {frame} mm"].append(position_error_mm(found.axis, real))
    offset, real_offset = calibration.offset.figures, truth.offset.figures
    z["offset distance"].append((offset.distance_mm - real_offset.distance_mm)
                                / offset.distance_std_mm)
    errors["offset distance mm"].append(offset.distance_mm - real_offset.distance_mm)
    if offset.move_camera_std_mm is not None:
        z["offset move"] += list((offset.move_camera_mm - real_offset.move_camera_mm)
                                 / offset.move_camera_std_mm)
    check = calibration.offset.verification
    if check is not None and check.distance_std_mm and after_move_mm is not None:
        z["distance after the move"].append((check.distance_mm - after_move_mm)
                                            / check.distance_std_mm)
    after = truth.extra.get(AFTER_MOVE_KEY)
    if check is not None and check.move_camera_std_mm is not None and after:
        # the operator's error put the camera off the axis by its part across the axis
        n = real_table.axes.pan.axis.direction
        error = np.asarray(after["alignment_error_mm"], float)
        left = -(error - (error @ n) * n)
        z["move left after the move"] += list((check.move_camera_mm - left)
                                              / check.move_camera_std_mm)
    for name, p in calibration.localization.positions.items():
        gap = p.xyz_mm - truth.localization.positions[name].xyz_mm
        z["positions"] += list(gap / p.xyz_std_mm)
        errors["position mm"].append(float(np.linalg.norm(gap)))
    return z, errors


def signed_errors(calibration: Calibration, truth: Calibration) -> dict[tuple[str, str], float]:
    """{(group, figure): signed error} of one calibration: the same figures on every seed,
    so that their means over the seeds show what repeats (intrinsics px, translations and
    positions mm, directions deg across the true axis)."""
    out = {}
    for name, camera in calibration.cameras.items():
        error = (camera.model.camera_matrix - truth.cameras[name].model.camera_matrix)
        for label, (i, j) in zip(INTRINSICS, ((0, 0), (1, 1), (0, 2), (1, 2)), strict=True):
            out["intrinsics px", f"{label} of {name}"] = float(error[i, j])
    for label, found, real in _placed(calibration, truth):
        group = "rig translation mm" if label.startswith("rig") else "registration mm"
        for axis, value in zip("xyz", found.pose.t - real.pose.t, strict=True):
            out[group, f"{label} {axis}"] = float(value)
    for name in ("pan", "tilt"):
        found = getattr(calibration.turntable.axes, name).axis
        real = getattr(truth.turntable.axes, name).axis
        across = real.across()
        sign = np.sign(found.direction @ real.direction)
        foot = found.foot(real.point_mm) - real.point_mm
        for k, e in enumerate(across, start=1):
            out[f"{name} direction in main deg", f"across {k}"] = float(
                np.degrees(sign * found.direction @ e))
            out[f"{name} position in main mm", f"across {k}"] = float(foot @ e)
    offset, real_offset = calibration.offset.figures, truth.offset.figures
    out["offset mm", "distance"] = offset.distance_mm - real_offset.distance_mm
    if offset.move_camera_std_mm is not None:
        for axis, value in zip("xyz", offset.move_camera_mm - real_offset.move_camera_mm,
                               strict=True):
            out["offset mm", f"move {axis}"] = float(value)
    for name, p in calibration.localization.positions.items():
        gap = p.xyz_mm - truth.localization.positions[name].xyz_mm
        for axis, value in zip("xyz", gap, strict=True):
            out["positions mm", f"{name} {axis}"] = float(value)
    return out


def print_repeating(by_mode: dict[str, dict[tuple[str, str], list[float]]]) -> None:
    """Per group: the share of its mean square error that the figures' biases make (their
    means' squares over the seeds, less those means' own noise), and its figure whose
    mean is the most standard errors from zero (|t|)."""
    print(f"\n{'what repeats on every seed':<32} {'joint':>30} {'sequential':>30}")
    groups = list(dict.fromkeys(group for group, _ in by_mode["joint"]))
    for group in groups:
        cells = []
        for errors in by_mode.values():
            figures = {f: np.array(v) for (g, f), v in errors.items() if g == group}
            if not figures:
                cells.append("—")
                continue
            means = {f: v.mean() for f, v in figures.items()}
            square = np.mean([np.mean(v ** 2) for v in figures.values()])
            bias = [max(means[f] ** 2 - v.var(ddof=1) / v.size, 0.0)  # the mean's own
                    for f, v in figures.items()]  # noise taken off its square
            share = np.mean(bias) / square
            t = {f: means[f] / (v.std(ddof=1) / np.sqrt(v.size)) for f, v in figures.items()}
            worst = max(t, key=lambda f: abs(t[f]))
            cells.append(f"{100 * share:3.0f} %, {worst} t {t[worst]:+.1f}")
        print(f"{group:<32} {cells[0]:>30} {cells[1]:>30}")


def cramer_rao(report, folder: Path) -> dict[str, float]:
    """The Cramér–Rao one-sigma of the axes' direction and position in main, the offset's
    distance and every position coordinate, from the joint problem's information at its
    solution (noises estimated), on the frames the steps used."""
    from core.procedures.adjustment.assembly import PAN, TILT, assemble
    from core.procedures.adjustment.covariance import JointCovariance
    from core.procedures.adjustment.figures import JointFigures
    from core.procedures.adjustment.solver import adjust

    results = report.steps
    used = [pair for result in results.values() for pair in result.used]
    computed = {s.address for result in results.values() for s in result.sections}
    imageset = load_imageset(folder / "imageset.yaml")
    assembled = assemble(imageset, used, report.calibration, computed)
    solution = adjust(assembled.problem, assembled.start)
    figures = JointFigures(assembled, solution.state,
                           JointCovariance.model_based(solution.information))
    out = {}
    for key, name in ((PAN, "pan"), (TILT, "tilt")):
        _, covariance = figures.axis(key, in_main=True)
        out[f"{name} direction in main deg"] = float(np.degrees(np.sqrt(
            covariance[0, 0] + covariance[1, 1])))
        out[f"{name} position in main mm"] = float(np.sqrt(covariance[2, 2] + covariance[3, 3]))
    _, covariance = figures.offset()
    out["offset distance mm"] = float(np.sqrt(covariance[0, 0]))
    names = sorted(report.calibration.localization.positions)
    target = next(imageset.targets[f.target] for f in imageset.frames if f.role == "localize")
    centre = target.object_points().mean(axis=0)
    _, covariance = figures.positions_and_covariance({n: centre for n in names})
    out["position mm"] = float(np.sqrt(np.trace(covariance) / len(names)))
    return out


def print_ratios(label: str, columns: list[list[float]]) -> None:
    """One row: each column's RMS of error over σ and its largest |error|/σ."""
    cells = []
    for values in columns:
        values = np.abs(np.array(values))
        cells.append(f"{np.sqrt(np.mean(values ** 2)):.2f} ({values.max():.1f})"
                     if values.size else "—")
    print(f"{label:<28} {cells[0]:>16} {cells[1]:>16}")


def gui_path(seeds: int) -> None:
    """The offset as the desktop application makes it: the main camera's intrinsics
    calibrated first from its own views (the `intrinsics` scenario, 15 views), then the
    offset sweep (the `offset` scenario) with them given; the distance's and the move's
    error over σ, joint and sequential."""
    z = {mode: defaultdict(list) for mode in ("joint", "sequential")}
    for seed in range(1, seeds + 1):
        views, sweep = FOLDER / f"intrinsics{seed}", FOLDER / f"offset{seed}"
        for name, folder in (("intrinsics", views), ("offset", sweep)):
            if not (folder / "truth.yaml").exists():
                run_job(simulate(name, folder, seed=100 + seed))
        truth = load_truth(sweep).calibration.offset.figures
        for mode in z:
            options = RunOptions(cache_folder=str(FOLDER / "cache"),
                                 sequential=mode == "sequential", by="benchmarks")
            cameras = run_job(run_batch(load_imageset(views / "imageset.yaml"), None,
                                        ["intrinsics"], options)).calibration
            offset = run_job(run_batch(load_imageset(sweep / "imageset.yaml"), cameras,
                                       ["offset"], options)).calibration.offset.figures
            z[mode]["distance"].append((offset.distance_mm - truth.distance_mm)
                                       / offset.distance_std_mm)
            if offset.move_camera_std_mm is not None:
                z[mode]["move"] += list((offset.move_camera_mm - truth.move_camera_mm)
                                        / offset.move_camera_std_mm)
    print(f"\nthe offset on the application's path ({seeds} seeds: intrinsics from 15 "
          "views, then the sweep): error over σ, RMS (largest |z|)")
    for key in ("distance", "move"):
        print_ratios(f"offset {key}", [z[mode].get(key, []) for mode in z])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="how many seeds (default 10)")
    parser.add_argument("--true-corners", type=float, metavar="SIGMA_PX",
                        help="chessboard corners: their true projections plus this noise")
    args = parser.parse_args()
    with true_corners(args.true_corners) if args.true_corners else nullcontext():
        compare(args.seeds)
    if not args.true_corners:
        gui_path(args.seeds)


def compare(seeds: int) -> None:
    """Print the tables of error over σ, accuracy and bounds over `seeds` seeds."""
    z = {mode: defaultdict(list) for mode in ("joint", "sequential")}
    errors = {mode: defaultdict(list) for mode in ("joint", "sequential")}
    bounds = defaultdict(list)
    signed = {mode: defaultdict(list) for mode in z}
    for seed in range(1, seeds + 1):
        folder = full_set(seed)
        truth = load_truth(folder)
        for mode in z:
            report = calibrated(folder, sequential=mode == "sequential")
            seed_z, seed_errors = ratios(report.calibration, truth.calibration,
                                         truth.distance_after_move_mm)
            for key, values in seed_z.items():
                z[mode][key] += values
            for key, values in seed_errors.items():
                errors[mode][key] += values
            for key, value in signed_errors(report.calibration, truth.calibration).items():
                signed[mode][key].append(value)
            if mode == "joint":
                for key, value in cramer_rao(report, folder).items():
                    bounds[key].append(value)
        print(f"seed {seed}: positions mean {np.mean(errors['joint']['position mm'][-12:]):.3f}"
              f" mm (sequential {np.mean(errors['sequential']['position mm'][-12:]):.3f})",
              flush=True)
    print(f"\n{seeds} seeds of `full`: error over reported σ, RMS (largest |z|)")
    print(f"{'figure':<28} {'joint':>16} {'sequential':>16}")
    for key in z["joint"]:
        print_ratios(key, [z[mode].get(key, []) for mode in z])
    for mode in z:
        inside = np.mean(np.abs(np.array(z[mode]["positions"])) < 2)
        print(f"position coordinates within 2σ ({mode}): {100 * inside:.0f} %")
    print(f"\n{'accuracy':<28} {'joint':>10} {'sequential':>10}  goal")
    for key, goal, summary in (("rig rotation deg", "0.05 every seed", np.max),
                               ("rig translation mm", "0.1 every seed", np.max),
                               ("position mm", "0.07 mean", np.mean),
                               ("position mm", "0.2 largest", np.max)):
        print(f"{key + (' (largest)' if summary is np.max else ' (mean)'):<28} "
              f"{summary(errors['joint'][key]):10.4f} "
              f"{summary(errors['sequential'][key]):10.4f}  {goal}")
    print(f"\n{'RMS error over the Cramér–Rao bound':<40} {'joint':>6} {'sequential':>10}"
          "  (goal: at most 1.2)")
    for key, values in bounds.items():
        bound = np.sqrt(np.mean(np.square(values)))
        cells = [np.sqrt(np.mean(np.square(errors[mode][key]))) / bound for mode in z]
        print(f"{key:<40} {cells[0]:6.2f} {cells[1]:10.2f}")
    if seeds > 2:
        print_repeating(signed)


if __name__ == "__main__":
    main()
