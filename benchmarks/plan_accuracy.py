"""A plan's predicted one-sigmas (`rotvis plan chain`, `core.planning.prediction`) against
what calibrating the plan's images gives: the one-sigmas the joint adjustment writes, and
the errors against the twin's truth.

Projected (white corner noise of 0.02 px, `core.twin.projected`; seeds 0 to N-1 of each
scenario): per class of figure, the RMS over its figures and seeds of written over
predicted (1 when the prediction is right, and the test's bound is 0.85-1.15 for each
figure), the smallest and largest of those ratios, and the RMS of error over predicted
(1 when the predicted σ is honest).

Rendered (`--rendered N`: the `full` scenario of seeds 0 to N-1, rendered, detected and
calibrated by `rotvis batch` once into build/bench-plan): each predicted with the noises
its calibration measured (each camera's by target and role, and the readings'), per
class the same columns over the seeds and the share of figures within ±15 %; then per
figure the RMS over the seeds, and the furthest figures with each seed's ratio.

Planned (`--planned N`): `rotvis plan chain --positions-mm 0.05` on the twin's rig, the
plan rendered by `rotvis simulate full --plan` for seeds 0 to N-1 and calibrated by
`rotvis batch` (into build/bench-plan, once), beside the `full` set of seed 0: per set,
its frames, the positions' mean and largest error against the truth, the σ written and
the RMS of error over σ.

Run: .venv/bin/python benchmarks/plan_accuracy.py [--seeds 10] [--scenarios full,rig-and-axes]
[--rendered 3] [--planned 3] (projected: some 8 s of CPU a seed of `full`; rendered: minutes,
once; planned: 5 minutes a seed, once).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from core.calibration.document import Calibration, load_calibration  # noqa: E402
from core.formats.imageset import load_imageset  # noqa: E402
from core.geometry.rotations import rotation_vector  # noqa: E402
from core.planning.noises import Noises  # noqa: E402
from core.planning.prediction import predict, written  # noqa: E402
from core.planning.sigmas import sigmas  # noqa: E402
from core.procedures.adjustment.assembly import assemble  # noqa: E402
from core.procedures.adjustment.covariance import covariance  # noqa: E402
from core.procedures.adjustment.figures import JointFigures  # noqa: E402
from core.procedures.adjustment.solver import adjust  # noqa: E402
from core.procedures.axes import direction_error_deg, position_error_mm  # noqa: E402
from core.twin.projected import DEFAULT_NOISE_PX, projected_set  # noqa: E402
from core.twin.truth import load_truth  # noqa: E402

FOLDER = ROOT / "build" / "bench-plan"
CLASSES = (("intrinsics", "intrinsics."), ("rig rotation", "rig.*rotation_deg"),
           ("rig translation", "rig.*translation_mm"), ("registration", "registration."),
           ("axes' directions", "axes*direction_deg"), ("axes' positions", "axes*position_mm"),
           ("skew and miss", "axes.s|axes.m"), ("offset", "offset."),
           ("positions", "positions."))


def class_of(name: str) -> str:
    for label, pattern in CLASSES:
        for alternative in pattern.split("|"):
            prefix, _, suffix = alternative.partition("*")
            if name.startswith(prefix) and name.endswith(suffix):
                return label
    return "other"


def errors(found: Calibration, truth: Calibration, after_move_mm: float | None
           ) -> dict[str, float]:
    """Each named figure's error against the truth, in its σ's sense: a difference, or
    the length of an error vector (a rotation's angle, an axis's, a position's)."""
    out = {}
    for name, camera in found.cameras.items():
        k, real = camera.model.camera_matrix, truth.cameras[name].model.camera_matrix
        for parameter, place in (("fx", (0, 0)), ("fy", (1, 1)), ("cx", (0, 2)), ("cy", (1, 2))):
            out[f"intrinsics.{name}.{parameter}"] = float(k[place] - real[place])
    placed = [(f"rig.{n}", p.pose, truth.rig.cameras[n].pose)
              for n, p in (found.rig.cameras.items() if found.rig else ())]
    if found.registration is not None:
        placed.append(("registration.main", found.registration.main.pose,
                       truth.registration.main.pose))
    for prefix, pose, real in placed:
        out[f"{prefix}.rotation_deg"] = float(np.degrees(np.linalg.norm(
            rotation_vector(pose.R @ real.R.T))))
        out[f"{prefix}.translation_mm"] = float(np.linalg.norm(pose.t - real.t))
    table = found.turntable
    if table is not None:
        real = truth.turntable.axes
        into_reference = truth.registration.main.pose if truth.registration else None
        for prefix, axes in (("axes", table.axes), ("axes_in_reference", table.in_reference)):
            if axes is None or (prefix == "axes_in_reference" and axes is table.axes):
                continue
            for name in ("pan", "tilt"):
                estimate, true = getattr(axes, name), getattr(real, name)
                if estimate is None:
                    continue
                axis = true.axis if prefix == "axes" else true.axis.moved(into_reference)
                out[f"{prefix}.{name}.direction_deg"] = direction_error_deg(estimate.axis, axis)
                out[f"{prefix}.{name}.position_mm"] = position_error_mm(estimate.axis, axis)
        if table.skew_deg is not None:
            out["axes.skew_deg"] = table.skew_deg - truth.turntable.skew_deg
            out["axes.miss_mm"] = table.miss_distance_mm - truth.turntable.miss_distance_mm
    if found.offset is not None:
        figures, real = found.offset.figures, truth.offset.figures
        out["offset.distance_mm"] = figures.distance_mm - real.distance_mm
        out["offset.azimuth_deg"] = figures.azimuth_deg - real.azimuth_deg
        check = found.offset.verification
        if check is not None and check.distance_mm is not None and after_move_mm is not None:
            out["offset.after_move_mm"] = check.distance_mm - after_move_mm
    if found.localization is not None:
        for name, position in found.localization.positions.items():
            out[f"positions.{name}_mm"] = float(np.linalg.norm(
                position.xyz_mm - truth.localization.positions[name].xyz_mm))
    return out


def projected(scenario: str, seeds: int) -> None:
    ratios, z = defaultdict(list), defaultdict(list)
    for seed in range(seeds):
        made = projected_set(scenario, seed)
        clean = projected_set(scenario, seed, noise_px=0.0)
        reading = made.truth.turntable.reading_noise_deg if made.truth.turntable else 0.003
        predicted = predict(clean.imageset, clean.frames, clean.truth,
                            Noises(DEFAULT_NOISE_PX, reading))
        computed = {s.address for s in made.truth.sections()}
        assembled = assemble(made.imageset, made.frames, made.truth, computed)
        solution = adjust(assembled.problem, assembled.start)
        figures = JointFigures(assembled, solution.state,
                               covariance(assembled.problem, solution))
        calibration = written(made.truth, computed, figures, solution, made.frames)
        achieved, error = sigmas(calibration), errors(calibration, made.truth,
                                                      made.distance_after_move_mm)
        for name, sigma in predicted.sigmas.items():
            ratios[class_of(name)].append(achieved[name].value / sigma.value)
            if name in error:
                z[class_of(name)].append(error[name] / sigma.value)
    print(f"\n{scenario}, projected ({DEFAULT_NOISE_PX} px), {seeds} seeds")
    table(ratios, z)


def table(ratios: dict[str, list[float]], z: dict[str, list[float]],
          within: bool = False) -> None:
    print(f"{'class':<18s} {'figures':>7s} {'written/predicted RMS':>22s} {'min':>6s} "
          f"{'max':>6s} {'error/predicted RMS':>20s}" + ("  within 15 %" if within else ""))
    for label, _ in CLASSES:
        if label not in ratios:
            continue
        r, e = np.array(ratios[label]), np.array(z.get(label, []))
        line = (f"{label:<18s} {r.size:7d} {np.sqrt(np.mean(r ** 2)):22.3f} {r.min():6.2f} "
                f"{r.max():6.2f} {np.sqrt(np.mean(e ** 2)) if e.size else float('nan'):20.2f}")
        if within:
            line += f"  {100 * np.mean(np.abs(r - 1) <= 0.15):9.0f} %"
        print(line)


def calibrated_set(name: str, simulate: list[str]) -> Path:
    """build/bench-plan/NAME: rendered by `rotvis simulate full SIMULATE...` and calibrated
    by `rotvis batch`, the first time."""
    folder = FOLDER / name
    calibration_file = folder / "calibration.yaml"
    if not calibration_file.exists():
        for command in (["simulate", "full", *simulate, "-o", str(folder), "-q"],
                        ["batch", str(folder / "imageset.yaml"), "-o", str(calibration_file),
                         "-q"]):
            subprocess.run([sys.executable, "-m", "app", *command], cwd=ROOT, check=True)
    return folder


def rendered(seeds: int) -> None:
    ratios, z, per_figure = defaultdict(list), defaultdict(list), defaultdict(list)
    for seed in range(seeds):
        folder = calibrated_set(f"full-seed{seed}", ["--seed", str(seed)])
        calibration, truth = load_calibration(folder / "calibration.yaml"), load_truth(folder)
        clean = projected_set("full", seed, noise_px=0.0)
        noises = Noises.measured(calibration, DEFAULT_NOISE_PX, 0.003)
        predicted = predict(clean.imageset, clean.frames, clean.truth, noises)
        achieved = sigmas(calibration)
        error = errors(calibration, truth.calibration, truth.distance_after_move_mm)
        for name, sigma in predicted.sigmas.items():
            if name in achieved:
                ratios[class_of(name)].append(achieved[name].value / sigma.value)
                per_figure[name].append(achieved[name].value / sigma.value)
            if name in error:
                z[class_of(name)].append(error[name] / sigma.value)
    print(f"\nfull, rendered (seeds 0 to {seeds - 1}), each predicted with the noises its "
          "calibration measured")
    table(ratios, z, within=True)
    rms = {name: float(np.sqrt(np.mean(np.square(r)))) for name, r in per_figure.items()}
    within = sum(abs(r - 1) <= 0.15 for r in rms.values())
    print(f"per figure, the RMS over the seeds of written/predicted: {within} of {len(rms)} "
          "within ±15 %; the furthest (each seed's):")
    for name in sorted(rms, key=lambda n: -abs(rms[n] - 1))[:8]:
        each = ", ".join(f"{r:.2f}" for r in per_figure[name])
        print(f"  {name:<36s} {rms[name]:5.2f}  ({each})")


def planned(seeds: int) -> None:
    plan = FOLDER / "positions-0.05.yaml"
    if not plan.exists():
        FOLDER.mkdir(parents=True, exist_ok=True)
        subprocess.run([sys.executable, "-m", "app", "plan", "chain", "--positions-mm", "0.05",
                        "-o", str(plan), "-q"], cwd=ROOT, check=True)
    sets = [("full, seed 0", calibrated_set("full-seed0", ["--seed", "0"]))]
    sets += [(f"the plan, seed {seed}", calibrated_set(
        f"planned-positions-seed{seed}", ["--plan", str(plan), "--seed", str(seed)]))
        for seed in range(seeds)]
    print(f"\nthe plan for the positions to 0.05 mm ({plan}), rendered and calibrated")
    print(f"{'set':<18s} {'frames':>6s} {'mean error mm':>14s} {'largest mm':>11s} "
          f"{'σ written mm':>14s} {'error/σ RMS':>12s}")
    for label, folder in sets:
        found = load_calibration(folder / "calibration.yaml").localization.positions
        truth = load_truth(folder).calibration.localization.positions
        error = np.array([np.linalg.norm(p.xyz_mm - truth[n].xyz_mm) for n, p in found.items()])
        sigma = np.array([p.radial_std_mm for p in found.values()])
        frames = len(load_imageset(folder / "imageset.yaml").frames)
        print(f"{label:<18s} {frames:6d} {error.mean():14.3f} {error.max():11.3f} "
              f"{f'{sigma.min():.3f}-{sigma.max():.3f}':>14s} "
              f"{np.sqrt(np.mean((error / sigma) ** 2)):12.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--scenarios", default="full,rig-and-axes")
    parser.add_argument("--rendered", type=int, default=0, metavar="SEEDS")
    parser.add_argument("--planned", type=int, default=0, metavar="SEEDS")
    args = parser.parse_args()
    for scenario in args.scenarios.split(",") if args.scenarios else ():
        projected(scenario, args.seeds)
    if args.rendered:
        rendered(args.rendered)
    if args.planned:
        planned(args.planned)


if __name__ == "__main__":
    main()
