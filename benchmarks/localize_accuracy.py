"""Accuracy and honesty of omnidirectional localization on the twin (issue 6).

For each seed: the rig and the axes are calibrated from the twin's `axes` scenario
(as benchmarks/axes_accuracy.py does: the true intrinsics given, everything else
measured), then the twin's `localize` scenario (the 7x7 circle grid of 15 mm at 12
places all around the rig, 0.75 to 1.45 m away, two frames each, readings with
0.003 deg of noise) is located through those axes. Printed per seed and over all:
the mean and largest position error (goals: 0.1 mm and 0.3 mm), the share of
positions within two reported sigmas (goal: 90 to 99 %), counted per coordinate:
each of x, y, z against its own sigma (95 % when honest); beside it the share of
whole errors within two `radial_std_mm` (the square root of the covariance's trace: some
99 % when honest) and the RMS of the error measured in its covariance
(sqrt(e^T C^-1 e / 3): 1 when honest); and the same
with the true axes given instead of the calibrated ones (what the localization
itself adds).

Errors: the distance of the located centroid from the true one, mm, in the main
camera's frame at pan = tilt = 0.

Run: .venv/bin/python benchmarks/localize_accuracy.py [--seeds N]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.axes_accuracy import rendered, true_intrinsics  # noqa: E402
from core.calibration.document import Calibration  # noqa: E402
from core.formats.imageset import load_imageset  # noqa: E402
from core.jobs import run_job  # noqa: E402
from core.pipeline.batch import run_batch  # noqa: E402
from core.pipeline.context import RunOptions  # noqa: E402
from core.twin.scenarios import simulate  # noqa: E402
from core.twin.truth import load_truth  # noqa: E402

OPTIONS = RunOptions(by="benchmarks/localize_accuracy.py")

FOLDER = Path(__file__).resolve().parents[1] / "build" / "bench-localize"


def localize_set(seed: int) -> Path:
    folder = FOLDER / f"seed{seed}"
    if not (folder / "truth.yaml").exists():
        run_job(simulate("localize", folder, seed=seed))
    return folder


def errors_and_sigmas(folder: Path, calibration: Calibration
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each position's error (mm), reported one-sigma (mm) and error in its covariance."""
    truth = load_truth(folder).calibration
    report = run_job(run_batch(load_imageset(folder), calibration, ["localize"], OPTIONS))
    located = report.calibration.localization.positions
    real = truth.localization.positions
    gaps = {name: p.xyz_mm - real[name].xyz_mm for name, p in located.items()}
    normalized = [gaps[name] @ np.linalg.solve(p.covariance_mm2, gaps[name])
                  for name, p in located.items()]
    inside = [np.abs(gaps[name]) < 2 * p.xyz_std_mm for name, p in located.items()]
    return (np.array([np.linalg.norm(g) for g in gaps.values()]),
            np.array([p.radial_std_mm for p in located.values()]), np.array(normalized),
            np.array(inside))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="how many seeds (default 5)")
    args = parser.parse_args()
    print(f"{'seed':>4} | {'calibrated axes: mean mm':>24} {'max mm':>7} {'in 2 sigma':>10} "
          f"{'whole':>6} {'radial_std_mm':>14} {'normalized':>10} | {'true axes: mean mm':>18} "
          f"{'max mm':>7} {'in 2 sigma':>10}")
    all_errors, all_inside, all_whole, all_normalized, true_errors, true_inside = ([], [], [],
                                                                                   [], [], [])
    for seed in range(args.seeds):
        axes_folder = rendered(seed)
        truth = load_truth(axes_folder).calibration
        calibrated = run_job(run_batch(load_imageset(axes_folder), true_intrinsics(truth),
                                       ["rig", "axes"], OPTIONS)).calibration
        folder = localize_set(seed)
        errors, sigmas, normalized, inside = errors_and_sigmas(folder, calibrated)
        exact = true_intrinsics(truth).with_results([truth.turntable])
        exact_errors, _, _, exact_inside = errors_and_sigmas(folder, exact)
        all_errors += list(errors)
        all_normalized += list(normalized)
        all_inside += list(inside.ravel())
        all_whole += list(errors < 2 * sigmas)
        true_errors += list(exact_errors)
        true_inside += list(exact_inside.ravel())
        print(f"{seed:>4} | {errors.mean():24.3f} {errors.max():7.3f} {inside.mean():10.0%} "
              f"{np.mean(errors < 2 * sigmas):6.0%} {sigmas.mean():14.3f} "
              f"{np.sqrt(normalized.mean() / 3):10.2f} | "
              f"{exact_errors.mean():18.3f} {exact_errors.max():7.3f} {exact_inside.mean():10.0%}")
    print(f" all | {np.mean(all_errors):24.3f} {np.max(all_errors):7.3f} "
          f"{np.mean(all_inside):10.0%} {np.mean(all_whole):6.0%} {'':>14} "
          f"{np.sqrt(np.mean(all_normalized) / 3):10.2f} | {np.mean(true_errors):18.3f} "
          f"{np.max(true_errors):7.3f} {np.mean(true_inside):10.0%}")
    print("goals: mean <= 0.1 mm, largest <= 0.3 mm, 90 to 99 % within two sigmas "
          f"({len(all_errors)} positions, {len(all_inside)} coordinates)")


if __name__ == "__main__":
    main()
