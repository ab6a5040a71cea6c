"""Accuracy and speed of the rig, registration and turntable axes on the twin (issue 5).

For each seed, renders the twin's `axes` scenario (seed 001's set-up: a board on the
turntable, four auxiliary cameras, rig and register shots, a pan sweep every 10 deg
and a tilt sweep every 5 deg; the default image quality) into build/bench-axes, gives
rotvis the cameras' true intrinsics and nothing else, runs the `rig` and `axes` steps
of `rotvis batch`, and prints beside the truth:
1. per seed: the rig's worst rotation and translation error over aux2..aux4 (goal
   0.02 deg, 0.1 mm; the chain before the joint fit beside it), the registration's
   (main in aux1), and both axes in aux1 from the joint fit and from seed 001's
   pipeline (goal for the joint fit: direction 0.01 deg, position 0.05 mm, and below
   seed 001's pipeline), with the joint fit's error over its reported sigma;
2. over all seeds: the RMS of those errors, and the RMS of error over sigma for the
   joint fit's axes (near 1 when the reported uncertainty is honest);
3. the axes in the main frame (the registration's error carried in, MATH.md 3.6);
4. the time of the rig and axes steps on a denser set (pan every 2.5 deg: some
   hundreds of images) from cold (empty detection cache) and again with the cache
   (goals: 60 s and 10 s on 2 cores).

Errors: direction in deg; position as the distance of the found axis from the true
axis's foot from the frame's origin, mm. All in aux1 unless said.

Run: .venv/bin/python benchmarks/axes_accuracy.py [--seeds N]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.calibration.document import Calibration  # noqa: E402
from core.formats.imageset import load_imageset  # noqa: E402
from core.jobs import run_job  # noqa: E402
from core.pipeline.batch import run_batch  # noqa: E402
from core.pipeline.context import RunOptions  # noqa: E402
from core.procedures.axes import direction_error_deg, position_error_mm  # noqa: E402
from core.procedures.rig import rotation_error_deg  # noqa: E402
from core.twin.scenarios import SimulationOptions, simulate  # noqa: E402
from core.twin.truth import load_truth  # noqa: E402

FOLDER = Path(__file__).resolve().parents[1] / "build" / "bench-axes"
DENSE_SWEEP = (-180.0, 177.5, 2.5)


def rendered(seed: int, options: SimulationOptions | None = None,
             name: str | None = None) -> Path:
    """The scenario's folder, rendered on first use and kept."""
    folder = FOLDER / (name or f"seed{seed}")
    if not (folder / "truth.yaml").exists():
        run_job(simulate("axes", folder, seed=seed, options=options or SimulationOptions()))
    return folder


def true_intrinsics(truth: Calibration) -> Calibration:
    """A calibration holding only the cameras' true intrinsics."""
    return Calibration().with_results(truth.cameras.values())


def errors_of(folder: Path) -> dict:
    """Every figure of one seed: {name: value}."""
    truth = load_truth(folder).calibration
    report = run_job(run_batch(load_imageset(folder), true_intrinsics(truth), ["rig", "axes"],
                               RunOptions(by="benchmarks/axes_accuracy.py")))
    calib = report.calibration
    out = {}
    rig_rotation, rig_translation, chain_rotation, chain_translation, rig_sigma = [], [], [], [], []
    for name, real in truth.rig.cameras.items():
        found = calib.rig.cameras[name]
        chained = calib.rig.chained[name]
        rig_rotation.append(rotation_error_deg(found.pose, real.pose))
        rig_translation.append(float(np.linalg.norm(found.pose.t - real.pose.t)))
        rig_sigma.append(rig_translation[-1] / found.translation_std_mm)
        chain_rotation.append(rotation_error_deg(chained, real.pose))
        chain_translation.append(float(np.linalg.norm(chained.t - real.pose.t)))
    out.update(rig_deg=max(rig_rotation), rig_mm=max(rig_translation),
               rig_sigma_mm=float(np.sqrt(np.mean(np.square(rig_sigma)))),
               chain_deg=max(chain_rotation), chain_mm=max(chain_translation))
    real_main, found_main = truth.registration.main.pose, calib.registration.main
    out.update(register_deg=rotation_error_deg(found_main.pose, real_main),
               register_mm=float(np.linalg.norm(found_main.pose.t - real_main.t)))
    out["register_sigma_mm"] = out["register_mm"] / found_main.translation_std_mm
    to_reference = real_main  # truth's axes are in main: carry them into aux1
    table = calib.turntable
    for axis in ("pan", "tilt"):
        real = getattr(truth.turntable.axes, axis).axis
        real_in_reference = real.moved(to_reference)
        joint = getattr(table.in_reference, axis)
        paper = getattr(table.seed_001, axis)
        in_main = getattr(table.axes, axis)
        out[f"{axis}_joint_deg"] = direction_error_deg(joint.axis, real_in_reference)
        out[f"{axis}_joint_mm"] = position_error_mm(joint.axis, real_in_reference)
        out[f"{axis}_paper_deg"] = direction_error_deg(paper.axis, real_in_reference)
        out[f"{axis}_paper_mm"] = position_error_mm(paper.axis, real_in_reference)
        out[f"{axis}_sigma_deg"] = out[f"{axis}_joint_deg"] / joint.direction_std_deg
        out[f"{axis}_sigma_mm"] = out[f"{axis}_joint_mm"] / joint.point_std_mm
        out[f"{axis}_main_deg"] = direction_error_deg(in_main.axis, real)
        out[f"{axis}_main_mm"] = position_error_mm(in_main.axis, real)
        out[f"{axis}_main_std_mm"] = in_main.point_std_mm
    return out


def print_accuracy(seeds: list[int]) -> None:
    rows = []
    print("1. per seed (aux1 frame; rig: worst of aux2..aux4)")
    print(f"{'seed':>4} | {'rig deg':>8} {'rig mm':>7} {'chain deg':>9} {'chain mm':>8} | "
          f"{'reg deg':>7} {'reg mm':>6} | axis  {'joint deg':>9} {'joint mm':>8} "
          f"{'paper deg':>9} {'paper mm':>8} {'err/sd deg':>10} {'err/sd mm':>9}")
    for seed in seeds:
        e = errors_of(rendered(seed))
        rows.append(e)
        for k, axis in enumerate(("pan", "tilt")):
            head = (f"{seed:>4} | {e['rig_deg']:8.4f} {e['rig_mm']:7.3f} {e['chain_deg']:9.4f} "
                    f"{e['chain_mm']:8.3f} | {e['register_deg']:7.4f} {e['register_mm']:6.3f} |"
                    if k == 0 else f"{'':>4} | {'':>35} | {'':>14} |")
            print(f"{head} {axis:<5} {e[f'{axis}_joint_deg']:9.4f} {e[f'{axis}_joint_mm']:8.4f} "
                  f"{e[f'{axis}_paper_deg']:9.4f} {e[f'{axis}_paper_mm']:8.4f} "
                  f"{e[f'{axis}_sigma_deg']:10.2f} {e[f'{axis}_sigma_mm']:9.2f}")

    def rms(key):
        return float(np.sqrt(np.mean([r[key] ** 2 for r in rows])))

    print(f"\n2. over {len(rows)} seeds: RMS (largest)")
    for key, goal in (("rig_deg", 0.02), ("rig_mm", 0.1), ("rig_sigma_mm", None),
                      ("chain_deg", None), ("chain_mm", None), ("register_deg", None),
                      ("register_mm", None), ("register_sigma_mm", None)):
        print(f"  {key:<16} {rms(key):8.4f} ({max(r[key] for r in rows):.4f})"
              + (f"   goal <= {goal}" if goal else ""))
    for axis in ("pan", "tilt"):
        for unit, goal in (("deg", 0.01), ("mm", 0.05)):
            joint, paper = f"{axis}_joint_{unit}", f"{axis}_paper_{unit}"
            print(f"  {axis} {unit:<3} joint {rms(joint):8.4f} ({max(r[joint] for r in rows):.4f})"
                  f"   goal <= {goal}   seed 001's pipeline {rms(paper):8.4f}   "
                  f"joint/paper {rms(joint) / rms(paper):5.2f}   err/sigma RMS "
                  f"{rms(f'{axis}_sigma_{unit}'):4.2f}")
    print("\n3. in the main frame (the registration carried in)")
    for axis in ("pan", "tilt"):
        print(f"  {axis:<4} direction {rms(f'{axis}_main_deg'):7.4f} deg, position "
              f"{rms(f'{axis}_main_mm'):6.3f} mm (reported sigma "
              f"{np.mean([r[f'{axis}_main_std_mm'] for r in rows]):6.3f} mm)")
    print("  (rig_sigma_mm, register_sigma_mm: RMS of translation error over its sigma)")


def print_speed() -> None:
    folder = rendered(100, SimulationOptions(sweep_deg=DENSE_SWEEP), name="dense")
    imageset = load_imageset(folder)
    truth = load_truth(folder).calibration
    axis_frames = sum(f.role.startswith("axis") for f in imageset.frames)
    print(f"\n4. speed: {len(imageset.frames)} images ({axis_frames} in the sweeps), "
          "rig and axes steps, 2 workers")
    with tempfile.TemporaryDirectory() as cache:
        for label in ("cold (empty detection cache)", "cached detections"):
            start = time.perf_counter()
            run_job(run_batch(imageset, true_intrinsics(truth), ["rig", "axes"],
                              RunOptions(cache_folder=cache, by="benchmarks/axes_accuracy.py")))
            print(f"  {label:<30} {time.perf_counter() - start:6.1f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="how many seeds (default 5)")
    parser.add_argument("--no-speed", action="store_true", help="skip the speed part")
    args = parser.parse_args()
    print_accuracy(list(range(args.seeds)))
    if not args.no_speed:
        print_speed()


if __name__ == "__main__":
    main()
