"""What the rendered corners' own errors do to the joint adjustment's figures, shot by
shot, on the sets of `benchmarks/joint_accuracy.py` (the twin's `full` scenario; its
sets and detections are kept in build/bench-joint).

Each chessboard corner's true error is its detection less its true projection (the
twin's board pose and intrinsics). Carried into a figure through the adjustment's
linearization at its solution, shot (cluster) c gives u_c = h^T J_c^T e_c, with
h = H^-1 g, g the figure's derivatives, J_c and e_c the shot's rows of the whitened
Jacobian and of the corners' true errors. Per seed:
- S1 = sum_c u_c^2: what a cluster-robust σ made from these errors would say;
- S2 = (sum_c u_c)^2: the error they put into the figure.
With errors independent from shot to shot the two agree on average. The seeds share
the rig's nominal geometry, so an error the detector makes alike on every seed is the
same u_c on each: that part (the mean of u_c over the seeds, its noise taken off) is
split off, with its share of S1 and the square of its sum over S1. Printed per
coordinate of each figure, over the seeds: sqrt(S2 / S1) (1 when the errors are
independent), the repeating part's share of S1 and its sum's, and sqrt(S2 / S1) of
what is left.

Where the repeating part is a large share of S1 and a small one of its sum, the
detector's deterministic error changes with the board's pose and cancels over the
sweep: the cluster-robust σ counts it shot by shot, the estimate does not have it.

Run: .venv/bin/python benchmarks/corner_error_pattern.py [--seeds N] (about 30 s a
seed once joint_accuracy.py has rendered and detected the sets; three minutes before).
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from joint_accuracy import calibrated, full_set, true_pixels  # noqa: E402

from core.formats.imageset import load_imageset  # noqa: E402
from core.procedures.adjustment.assembly import PAN, TILT, assemble  # noqa: E402
from core.procedures.adjustment.covariance import JointCovariance  # noqa: E402
from core.procedures.adjustment.figures import JointFigures  # noqa: E402
from core.procedures.adjustment.problem import JointProblem  # noqa: E402
from core.procedures.adjustment.solver import adjust, inverse_information  # noqa: E402
from core.twin.truth import load_truth  # noqa: E402


def figure_functions(figures: JointFigures) -> list[tuple[list[str], object, list[str]]]:
    """(label of each coordinate, function of a state, the blocks it depends on) of the
    axes' directions across them (in aux1 and in main) and of the offset."""
    out = []
    for key, name in ((PAN, "pan"), (TILT, "tilt")):
        for in_main in (False, True):
            _, change, keys = figures.axis_change(key, in_main)
            where = "main" if in_main else "aux1"
            out.append(([f"{name} direction in {where} ({k})" for k in (1, 2)],
                        lambda s, change=change: change(s)[:2], keys))
    out.append((["offset distance"] + [f"offset move {a}" for a in "xyz"],
                lambda s: figures.offset_at(s)[[0, 2, 3, 4]], figures.offset_keys()))
    out.append((["distance after the move"], lambda s: figures.offset_at(s, moved=True)[:1],
                figures.offset_keys(moved=True)))
    return out


def shot_contributions(folder: Path) -> dict[str, dict[str, float]]:
    """{figure coordinate: {shot (its first image): u_c}} for one seed's set."""
    truth = load_truth(folder).calibration
    frames = {f["image"]: f for f in truth.extra["frames"]}
    report = calibrated(folder, sequential=False)
    used = [pair for result in report.steps.values() for pair in result.used]
    computed = {s.address for result in report.steps.values() for s in result.sections}
    assembled = assemble(load_imageset(folder / "imageset.yaml"), used, report.calibration,
                         computed)
    problem = assembled.problem
    solution = adjust(problem, assembled.start)
    state = solution.state
    true_points = []
    for observation in problem.observations:
        if "chessboard" in observation.noise_group and observation.image in frames:
            observation = replace(observation, points_px=true_pixels(
                truth, frames[observation.image], observation.camera.split(" ", 1)[1],
                observation.object_points))
        true_points.append(observation)
    exact = JointProblem(true_points, problem.priors, problem.readings)
    noise = solution.noise_px, solution.reading_noise_deg
    found = problem.evaluate(state, *noise, robust=False)
    errors = found.residuals - exact.evaluate(state, *noise, robust=False,
                                              with_jacobian=False).residuals
    cluster = np.full(len(errors), -1)
    first_image = {}
    for observation, rows in zip(problem.observations, found.observation_rows, strict=True):
        cluster[rows.start:rows.stop] = observation.cluster
        first_image.setdefault(observation.cluster, observation.image)
    on = cluster >= 0
    inverse = inverse_information(solution.information)
    figures = JointFigures(assembled, state, JointCovariance.model_based(solution.information))
    out = {}
    for labels, function, keys in figure_functions(figures):
        for label, row in zip(labels, figures.gradient(function, keys), strict=True):
            carried = (found.jacobian @ (inverse @ row)) * errors
            per = np.bincount(cluster[on], weights=carried[on], minlength=max(first_image) + 1)
            out[label] = {first_image[c]: per[c] for c in first_image}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="how many seeds (default 10)")
    args = parser.parse_args()
    if args.seeds < 2:
        parser.error("--seeds: at least 2 (the part that repeats is found across seeds)")
    by_figure = defaultdict(list)
    for seed in range(1, args.seeds + 1):
        for label, shots in shot_contributions(full_set(seed)).items():
            by_figure[label].append(shots)
        print(f"seed {seed} done", flush=True)
    print(f"\n{args.seeds} seeds of `full`: the chessboard corners' true errors carried into "
          "each figure, shot by shot")
    print(f"{'figure':<32} {'shots':>5} {'sqrt(S2/S1)':>11} {'repeating: of S1':>17} "
          f"{'of its sum':>10} {'the rest: sqrt(S2/S1)':>22}")
    for label, seeds in by_figure.items():
        shots = sorted(set.intersection(*(set(s) for s in seeds)))
        u = np.array([[s[c] for c in shots] for s in seeds])  # seeds x shots
        s1, s2 = np.mean(np.sum(u ** 2, axis=1)), np.mean(u.sum(axis=1) ** 2)
        pattern = u.mean(axis=0)
        pattern_squares = np.sum(pattern ** 2) - np.sum(u.var(axis=0, ddof=1)) / len(u)
        rest = u - pattern
        rest_ratio = np.mean(rest.sum(axis=1) ** 2) / np.mean(np.sum(rest ** 2, axis=1))
        print(f"{label:<32} {len(shots):5d} {np.sqrt(s2 / s1):11.2f} "
              f"{pattern_squares / s1:17.2f} {pattern.sum() ** 2 / s1:10.2f} "
              f"{np.sqrt(rest_ratio):22.2f}")


if __name__ == "__main__":
    main()
