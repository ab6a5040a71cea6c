"""Accuracy of the optical-centre-to-pan-axis distance: the bound and three estimators.

A camera turns about the pan axis before a static chessboard (seed 000, MATH.md
section 4). Everything here is synthetic: every corner is projected exactly with the
camera model and Gaussian noise is added, so the truth is known. Prints six tables:
0. Seed 000's Tables 2 and 3 reproduced from their printed pixels by the closed form.
1. The Cramér–Rao bound on the distance (`cramer_rao_distance_std`) on seed 000's
   simulated geometry for the sweeps MATH.md quotes and for -12..+12 deg in 1.5 and
   0.5 deg steps (the project's goals: about 0.029 and 0.018 mm).
2. Monte Carlo on that geometry, 100 seeded runs per sweep: the RMS error of the
   distance of the joint fit (readings known), the coordinate-transformation method
   and the closed form (frames at 0 and +12 deg); the joint fit's RMS over the bound
   (goal <= 1.2), the closed form's over the joint's (goal >= 10), and the joint
   fit's reported std against its RMS error (honesty).
3. 100 random geometries with the optical centre off the axis in any direction: the
   RMS over geometries of the joint fit's error over the bound (goal <= 1.2), every
   method's RMS error, closed form / joint (goal >= 10), and the order
   joint < coordinate transformation < closed form (goal).
4. As 2 (1.5 deg steps, 50 runs) with 0.003 deg of noise on the true angles, the
   nominal readings given to the fit, which estimates the readings' noise.
5. Seed 000's Table 4 (two-view closed form, 0..1 px noise) beside ours.

Frames and units: the camera frame at reading 0 is the world (OpenCV axes, mm); the
pan axis (unit direction n, point o) is written in it. At reading α the camera's pose
in that frame is `axis.motion(α)` (T_cam0_camα), so the static board (pose board0,
board to cam0) is seen as `board0.then(axis.motion(α).inverse())`. The true distance
is `axis.distance_to(0)`; errors are estimated minus true distance, mm. Angles in deg.

The joint fit starts from the coordinate-transformation method, as `core.pipeline`
does. The closed form's distance is the mean over its corner pairs (as seed 000
averages them); the median of the pairs is shown beside it. Table 0 reproduces seed
000's Tables 2 and 3 from their printed pixels.

The Monte Carlo loops run in a pool of 2 processes ('fork'), OpenCV and BLAS on one
thread each; the whole run takes about 3 minutes on 2 cores.

Run: .venv/bin/python benchmarks/offset_accuracy.py
"""

from __future__ import annotations

import os

for _variable in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")  # one thread per worker: the pool uses the cores

import multiprocessing  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.seed000_tables import (  # noqa: E402
    TABLE_2,
    TABLE_3,
    rounding_allowance,
    row_distance,
)
from core.errors import RotvisError  # noqa: E402
from core.geometry.camera import CameraModel  # noqa: E402
from core.geometry.kinematics import Axis, Pose, rotation_about  # noqa: E402
from core.geometry.targets import Target  # noqa: E402
from core.procedures.offset import (  # noqa: E402
    OffsetView,
    coordinate_transformation,
    cramer_rao_distance_std,
    joint_fit,
)
from core.procedures.offset_closed_form import closed_form_on_frames  # noqa: E402
from core.twin.rig import board_facing, sees  # noqa: E402

# seed 000's simulated geometry (its section 3; MATH.md section 4)
CAMERA = CameraModel(np.array([[1700.0, 0.0, 600.0], [0.0, 1700.0, 500.0], [0.0, 0.0, 1.0]]),
                     np.zeros(5), (1224, 1025))
BOARD = Target("chessboard", (11, 8), 15.0)
AXIS = Axis([0.0, -1.0, 0.0], [0.0, 0.0, -50.0])  # 50 mm behind the optical centre
BOARD0 = board_facing(BOARD, [0.0, 0.0, 850.0], [0.0, 0.0, 0.0])  # face-on, optical axis
NOISE_PX = 0.29  # corner noise, px per coordinate (the std of seed 000's 0..1 px noise)

COARSE = np.arange(-12.0, 12.0 + 1e-9, 1.5)  # 17 frames
FINE = np.arange(-12.0, 12.0 + 1e-9, 0.5)  # 49 frames
CLOSED_FORM_PAIR = (0.0, 12.0)  # the closed form's two frames in tables 2 and 4 (deg)

RUNS = {"coarse": 100, "fine": 100}  # table 2
GEOMETRIES = 100  # table 3
READING_NOISE_RUNS = 50  # table 4
READING_NOISE_DEG = 0.003
TABLE4_RUNS = 100  # table 5, per angle and noise model

BOUND_GOAL_RATIO = 1.2  # joint fit's RMS error over the bound, at most
CLOSED_OVER_JOINT_GOAL = 10.0  # closed form's RMS error over the joint fit's, at least
BOUND_GOALS_MM = {"coarse": 0.029, "fine": 0.018}  # table 1, "about": within 10 %
DEGENERATE_MM = 100.0  # a bound above this: the sweep does not fix the distance

WORKERS = 2


# --- synthetic sweeps -----------------------------------------------------------------------

def board_at(axis: Axis, board0: Pose, angle_deg: float) -> Pose:
    """The static board in the camera (board_in_camera) at the true angle."""
    return board0.then(axis.motion(angle_deg).inverse())


def synthetic_views(axis: Axis, board0: Pose, readings: np.ndarray, rng: np.random.Generator,
                    noise_px: float = NOISE_PX, reading_noise_deg: float = 0.0,
                    uniform: bool = False, in_image_only: bool = False) -> list[OffsetView]:
    """One frame per reading: every corner projected exactly at the true angle (the
    reading plus Gaussian reading noise) and Gaussian pixel noise `noise_px` per
    coordinate, or uniform noise in [0, 1) px (seed 000's); the views keep the nominal
    readings. `in_image_only` keeps just the corners inside the image."""
    ids = np.arange(BOARD.point_count)
    width, height = CAMERA.image_size
    views = []
    for reading in readings:
        angle = reading + (rng.normal(0.0, reading_noise_deg) if reading_noise_deg else 0.0)
        points = CAMERA.project(board_at(axis, board0, angle).apply(BOARD.object_points()))
        points = points + (rng.uniform(0.0, 1.0, points.shape) if uniform
                           else rng.normal(0.0, noise_px, points.shape))
        keep = np.ones(len(ids), bool)
        if in_image_only:
            keep = np.all((points >= 0) & (points <= [width - 1, height - 1]), axis=1)
        views.append(OffsetView(f"{reading:+.1f}", float(reading), ids[keep], points[keep]))
    return views


# --- one Monte Carlo run ---------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Run:
    """One noisy sweep: the truth, the readings, the seed and what to fit."""

    axis: Axis
    board0: Pose
    readings: np.ndarray
    seed: tuple[int, ...]
    reading_noise_deg: float = 0.0  # on the true angles
    fit_reading_noise: float | None = 0.0  # joint_fit's reading_noise_deg
    closed_pair: tuple[float, float] | None = CLOSED_FORM_PAIR  # None: the pipeline's rule
    bound: bool = False  # also the Cramér–Rao bound of this geometry


def run_one(run: Run) -> dict:
    """Distance errors (mm) of every method on one noisy sweep; NaN where a method failed.
    Keys: joint, joint_std, joint_prior (the readings' noise the fit took), transform,
    closed (mean over the corner pairs), closed_median, bound. The joint fit starts, as
    in the pipeline, from the coordinate transformation."""
    rng = np.random.default_rng(run.seed)
    truth = run.axis.distance_to(np.zeros(3))
    views = synthetic_views(run.axis, run.board0, run.readings, rng,
                            reading_noise_deg=run.reading_noise_deg)
    out = {"frames": len(views)}
    try:
        transform = coordinate_transformation(CAMERA, BOARD, views)
        out["transform"] = transform.distance_mm - truth
        joint = joint_fit(CAMERA, BOARD, views, start=transform,
                          reading_noise_deg=run.fit_reading_noise)
        out.update(joint=joint.distance_mm - truth, joint_std=joint.distance_std_mm,
                   joint_prior=joint.reading_noise_deg)
    except RotvisError:
        out.setdefault("transform", np.nan)
        out.update(joint=np.nan, joint_std=np.nan, joint_prior=np.nan)
    if run.closed_pair is None:
        first = min(views, key=lambda v: abs(v.reading_deg))
        last = max(views, key=lambda v: abs(v.reading_deg - first.reading_deg))
    else:
        first, last = (min(views, key=lambda v, r=r: abs(v.reading_deg - r))
                       for r in run.closed_pair)
    try:
        closed = closed_form_on_frames(CAMERA, BOARD.object_points(), first.ids,
                                       first.points_px, last.ids, last.points_px,
                                       last.reading_deg - first.reading_deg, NOISE_PX)
        out["closed"] = closed.mean_mm - truth
        out["closed_median"] = float(np.median(closed.per_pair_mm)) - truth
    except RotvisError:
        out["closed"] = out["closed_median"] = np.nan
    if run.bound:
        out["bound"] = cramer_rao_distance_std(CAMERA, BOARD, run.axis, run.board0,
                                               run.readings, NOISE_PX)
    return out


def _worker_setup() -> None:
    cv2.setNumThreads(1)


def run_all(runs: list[Run], pool) -> dict[str, np.ndarray]:
    """The runs' results, key by key, in the runs' order."""
    results = list(pool.imap(run_one, runs, chunksize=1))
    keys = sorted({k for r in results for k in r})
    return {k: np.array([r.get(k, np.nan) for r in results], float) for k in keys}


def rms(values: np.ndarray) -> float:
    """RMS over the finite values (NaN if none)."""
    values = np.asarray(values, float)
    values = values[np.isfinite(values)]
    return float(np.sqrt(np.mean(values**2))) if values.size else float("nan")


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def failed(values: np.ndarray) -> int:
    return int(np.sum(~np.isfinite(values)))


# --- table 1: the bound ----------------------------------------------------------------------

def bound_table() -> dict[str, float]:
    """Table 1; returns the bounds of the two ±12° sweeps (mm)."""
    sweeps = [("two views, 0 and 6 deg", np.array([0.0, 6.0]), 0.26, None),
              ("two views, 0 and 18 deg", np.array([0.0, 18.0]), 0.16, None),
              ("19 views, 0..18 deg", np.linspace(0.0, 18.0, 19), 0.08, None),
              ("21 views, -30..+30 deg", np.linspace(-30.0, 30.0, 21), 0.01, None),
              ("17 views, -12..+12 step 1.5", COARSE, None, "coarse"),
              ("49 views, -12..+12 step 0.5", FINE, None, "fine")]
    print(f"{'sweep':30s}{'bound mm':>12s}{'MATH.md':>9s}{'all seen':>10s}  goal")
    bounds = {}
    for name, readings, quoted, key in sweeps:
        bound = cramer_rao_distance_std(CAMERA, BOARD, AXIS, BOARD0, readings, NOISE_PX)
        seen = all(sees(CAMERA, BOARD, board_at(AXIS, BOARD0, r)) for r in readings)
        shown = f"{bound:12.4f}" if bound < DEGENERATE_MM else f"{'degenerate':>12s}"
        row = (f"{name:30s}{shown}{f'{quoted:.2f}' if quoted else '':>9s}"
               f"{'yes' if seen else 'no':>10s}")
        if key:
            goal = BOUND_GOALS_MM[key]
            bounds[key] = bound
            row += f"  about {goal} mm (±10 %): {verdict(abs(bound - goal) <= 0.1 * goal)}"
        elif bound >= DEGENERATE_MM:
            row += f"  ({bound:.3g} mm: the axis direction is free)"
        print(row)
    return bounds


# --- table 2: Monte Carlo on seed 000's geometry ---------------------------------------------

def method_rows(results: dict[str, np.ndarray], bound: float | None,
                relabel: dict[str, str] | None = None) -> None:
    """Rows of RMS error, mean error (bias) and failures per method; `bound` (mm) gives
    an RMS / bound column; `relabel` renames rows by key."""
    labels = [("joint", "joint fit (reading_noise_deg=0.0)"),
              ("transform", "coordinate transformation"),
              ("closed", "closed form, 2 frames (pair mean)"),
              ("closed_median", "closed form, median of pairs")]
    for key, label in labels:
        label = (relabel or {}).get(key, label)
        if key not in results or not np.any(np.isfinite(results[key])):
            continue
        errors = results[key]
        row = (f"  {label:42s}{rms(errors):10.4f}{np.nanmean(errors):+10.4f}"
               f"{failed(errors):7d}")
        if bound:
            row += f"{rms(errors) / bound:10.2f}"
        print(row)


def method_header(with_bound: bool) -> None:
    print(f"  {'method':42s}{'RMS mm':>10s}{'mean mm':>10s}{'failed':>7s}"
          f"{'RMS/bound' if with_bound else '':>10s}")


def goal_lines(results: dict[str, np.ndarray], bound: float) -> None:
    """The goals of table 2 for the joint fit: near the bound, far better than the closed
    form (the ordering of all three methods is table 3's goal: on seed 000's geometry the
    closed form's assumption holds exactly, and PnP's noise is what limits the transform)."""
    joint, closed = rms(results["joint"]), rms(results["closed"])
    ratio = joint / bound
    print(f"  goals: RMS/bound {ratio:.2f} <= {BOUND_GOAL_RATIO}: "
          f"{verdict(ratio <= BOUND_GOAL_RATIO)};"
          f" closed/joint {closed / joint:.1f} >= {CLOSED_OVER_JOINT_GOAL:g}: "
          f"{verdict(closed / joint >= CLOSED_OVER_JOINT_GOAL)}")


def honesty_line(results: dict[str, np.ndarray], key: str) -> None:
    std = results[f"{key}_std"]
    mean_std, error = float(np.nanmean(std)), rms(results[key])
    print(f"  honesty ({key}): mean reported distance_std_mm {mean_std:.4f}, RMS error "
          f"{error:.4f}, RMS/std {error / mean_std:.2f} (1 when honest)")


def seed000_monte_carlo(bounds: dict[str, float], pool) -> dict[str, dict]:
    """Table 2; returns the results per sweep."""
    out = {}
    for key, readings, label in (("coarse", COARSE, "-12..+12 step 1.5 (17 frames)"),
                                 ("fine", FINE, "-12..+12 step 0.5 (49 frames)")):
        runs = [Run(AXIS, BOARD0, readings, (2, 1 if key == "coarse" else 2, k))
                for k in range(RUNS[key])]
        start = time.perf_counter()
        results = run_all(runs, pool)
        took = time.perf_counter() - start
        priors = results["joint_prior"]
        print(f"\n  {label}: {len(runs)} runs, bound {bounds[key]:.4f} mm, {took:.0f} s; "
              f"readings' prior the fit took with reading_noise_deg=0.0: "
              f"{np.nanmean(priors):g} deg")
        method_header(True)
        method_rows(results, bounds[key])
        goal_lines(results, bounds[key])
        honesty_line(results, "joint")
        out[key] = results
    return out


# --- table 3: random geometries ----------------------------------------------------------------

def random_geometry(rng: np.random.Generator) -> tuple[Axis, Pose, np.ndarray]:
    """An axis (0, -1, 0) tilted by up to 1°, the optical centre 20 to 100 mm from it in
    any direction perpendicular to it, a board at 700 to 1000 mm on the optical axis
    turned by up to ±10° about its x and y, and the readings of the ±12° sweep in 1.5°
    steps in which the whole board is seen."""
    up = np.array([0.0, -1.0, 0.0])
    tilt_about = rotation_about(up, rng.uniform(0.0, 2 * np.pi)) @ [1.0, 0.0, 0.0]
    n = rotation_about(tilt_about, np.radians(rng.uniform(0.0, 1.0))) @ up
    e1 = np.cross(n, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    azimuth = rng.uniform(0.0, 2 * np.pi)
    foot = rng.uniform(20.0, 100.0) * (np.cos(azimuth) * e1 + np.sin(azimuth) * e2)
    axis = Axis(n, foot)  # the move onto the axis is `foot`, in any direction
    distance = rng.uniform(700.0, 1000.0)
    face_on = board_facing(BOARD, [0.0, 0.0, distance], [0.0, 0.0, 0.0])
    turn = cv2.Rodrigues(np.array([np.radians(rng.uniform(-10, 10)), 0.0, 0.0]))[0] @ \
        cv2.Rodrigues(np.array([0.0, np.radians(rng.uniform(-10, 10)), 0.0]))[0]
    centre = np.array([0.0, 0.0, distance])
    board0 = face_on.then(Pose(turn, centre - turn @ centre))  # turned about its centre
    readings = np.array([r for r in COARSE if sees(CAMERA, BOARD, board_at(axis, board0, r))])
    return axis, board0, readings


def random_geometries(pool) -> None:
    """Table 3: one noisy run per method and the bound on each of GEOMETRIES geometries."""
    runs, drawn = [], 0
    while len(runs) < GEOMETRIES:
        axis, board0, readings = random_geometry(np.random.default_rng((3, drawn)))
        drawn += 1
        if len(readings) >= 3:
            runs.append(Run(axis, board0, readings, (3, 1, drawn), closed_pair=None,
                            bound=True))
    start = time.perf_counter()
    results = run_all(runs, pool)
    took = time.perf_counter() - start
    frames = results["frames"]
    distances = np.array([r.axis.distance_to(np.zeros(3)) for r in runs])
    print(f"  {len(runs)} geometries ({drawn} drawn, {drawn - len(runs)} with fewer than 3 "
          f"frames seen), {frames.min():.0f} to {frames.max():.0f} frames, offsets "
          f"{distances.min():.0f} to {distances.max():.0f} mm, {took:.0f} s")
    bound = results["bound"]
    print(f"  bound: median {np.median(bound):.4f} mm, {bound.min():.4f} to {bound.max():.4f}")
    method_header(False)
    method_rows(results, None)
    ratio = rms(results["joint"] / bound)
    joint, transform, closed = (rms(results[k]) for k in ("joint", "transform", "closed"))
    print(f"  goals: RMS of error/bound {ratio:.2f} <= {BOUND_GOAL_RATIO}: "
          f"{verdict(ratio <= BOUND_GOAL_RATIO)}; closed/joint {closed / joint:.1f} >= "
          f"{CLOSED_OVER_JOINT_GOAL:g}: {verdict(closed / joint >= CLOSED_OVER_JOINT_GOAL)}; "
          f"joint < transform < closed form ({joint:.3g} < {transform:.3g} < {closed:.3g}): "
          f"{verdict(joint < transform < closed)}; worst |error|/bound "
          f"{np.nanmax(np.abs(results['joint']) / bound):.2f}")


# --- table 4: reading noise --------------------------------------------------------------------

def reading_noise(pool) -> None:
    """Table 4: 0.003° of noise on the true angles; the fit estimates the readings' noise."""
    bound = cramer_rao_distance_std(CAMERA, BOARD, AXIS, BOARD0, COARSE, NOISE_PX,
                                    reading_noise_deg=READING_NOISE_DEG)
    runs = [Run(AXIS, BOARD0, COARSE, (4, k), reading_noise_deg=READING_NOISE_DEG,
                fit_reading_noise=None) for k in range(READING_NOISE_RUNS)]
    start = time.perf_counter()
    results = run_all(runs, pool)
    took = time.perf_counter() - start
    print(f"  {len(runs)} runs, bound with {READING_NOISE_DEG} deg reading noise "
          f"{bound:.4f} mm, {took:.0f} s; the fit's estimate of the readings' noise: mean "
          f"{np.nanmean(results['joint_prior']):.4f} deg, "
          f"{np.nanmin(results['joint_prior']):.4f} to {np.nanmax(results['joint_prior']):.4f}")
    method_header(True)
    method_rows(results, bound, {"joint": "joint fit (reading_noise_deg=None)"})
    honesty_line(results, "joint")


# --- table 5: seed 000's Table 4 ---------------------------------------------------------------

def seed000_table4(table2: dict[str, dict], bounds: dict[str, float]) -> None:
    """Table 5: the two-view closed form at 6, 12 and 18° as seed 000 ran it (its 0..1 px
    noise, read as uniform in [0, 1) px per coordinate) and with Gaussian 0.29 px,
    corners inside the image only, beside seed 000's figures and our joint fit's."""
    reported = {6.0: (49.84, 0.64), 12.0: (50.09, 0.44), 18.0: (50.12, 0.41)}
    print(f"  {'':34s}{'turn':>5s}{'mean mm':>9s}{'std mm':>8s}{'median':>8s}{'std':>6s}"
          f"{'per-pair std':>14s}")
    for turn, (mean, std) in reported.items():
        print(f"  {'seed 000 Table 4 (10 runs)':34s}{turn:5.0f}{mean:9.2f}{std:8.2f}")
        for uniform, label in ((True, "ours, closed form, U[0,1) px"),
                               (False, f"ours, closed form, N(0,{NOISE_PX}) px")):
            values, medians, spreads = [], [], []
            for k in range(TABLE4_RUNS):
                rng = np.random.default_rng((5, int(turn), int(uniform), k))
                before, after = synthetic_views(AXIS, BOARD0, np.array([0.0, turn]), rng,
                                                uniform=uniform, in_image_only=True)
                closed = closed_form_on_frames(CAMERA, BOARD.object_points(), before.ids,
                                               before.points_px, after.ids, after.points_px,
                                               turn, NOISE_PX)
                values.append(closed.mean_mm)
                medians.append(np.median(closed.per_pair_mm))
                spreads.append(closed.spread_mm)
            print(f"  {label:34s}{turn:5.0f}{np.mean(values):9.2f}{np.std(values, ddof=1):8.2f}"
                  f"{np.mean(medians):8.2f}{np.std(medians, ddof=1):6.2f}"
                  f"{np.mean(spreads):14.2f}")
    for key, label in (("coarse", "step 1.5"), ("fine", "step 0.5")):
        joint = table2[key]["joint"]
        print(f"  ours, joint fit, -12..+12 {label}: RMS error {rms(joint):.4f} mm "
              f"(bound {bounds[key]:.4f}); seed 000's best std 0.41 mm is "
              f"{0.41 / rms(joint):.0f} times larger")
    print(f"  (ours: {TABLE4_RUNS} runs, 50 mm true, corners inside the image; mean/std: "
          "of the pair mean over runs; median/std: of the pairs' median;\n   per-pair std: "
          "the spread of l over one run's corner pairs, as of one pair like seed 000's)")


def seed000_tables() -> None:
    """Table 0: each row of seed 000's Tables 2 and 3, its printed l and ours."""
    print(f"  {'table':6s}{'turn':>5s}{'D mm':>7s}{'printed l':>11s}{'ours':>9s}"
          f"{'rounding allows':>17s}  agrees")
    for name, table in (("2", TABLE_2), ("3", TABLE_3)):
        for row in table:
            ours, allowed = row_distance(row), rounding_allowance(row)
            print(f"  {name:6s}{row[0]:5.0f}{row[5]:7.0f}{row[6]:11.2f}{ours:9.3f}"
                  f"{allowed:17.3f}  {verdict(abs(ours - row[6]) <= allowed)}")


def main() -> None:
    start = time.perf_counter()
    width, height = CAMERA.image_size
    print(f"Camera {width}x{height}, f {CAMERA.camera_matrix[0, 0]:.0f} px, principal point "
          f"({CAMERA.camera_matrix[0, 2]:.0f}, {CAMERA.camera_matrix[1, 2]:.0f}), no distortion;"
          f" chessboard {BOARD.grid[0]}x{BOARD.grid[1]} of {BOARD.spacing_mm:g} mm; corner "
          f"noise {NOISE_PX} px; {WORKERS} worker processes")
    print("\n0. Seed 000's Tables 2 and 3 by the corrected closed form (f 1700 px, principal "
          "point (600, 500))")
    seed000_tables()
    print("\n1. Cramér–Rao bound on the distance, seed 000's geometry (board face-on at 850 mm"
          " on the optical axis,\n   pan axis (0, -1, 0) 50 mm behind the optical centre, "
          "readings exact; the fit frees the axis direction)")
    bounds = bound_table()
    with multiprocessing.get_context("fork").Pool(WORKERS, initializer=_worker_setup) as pool:
        print("\n2. Monte Carlo on seed 000's geometry: distance errors (estimate - 50 mm), "
              f"readings exact; closed form on\n   the frames at {CLOSED_FORM_PAIR[0]:g} and "
              f"{CLOSED_FORM_PAIR[1]:+g} deg; joint fit started from the coordinate transformation")
        table2 = seed000_monte_carlo(bounds, pool)
        print(f"\n3. {GEOMETRIES} random geometries, the optical centre 20..100 mm off the axis "
              "in any direction, axis tilted\n   up to 1 deg, board 700..1000 mm turned up to "
              "±10 deg; -12..+12 step 1.5, frames that see the whole board;\n   one run each; "
              "closed form on the frames nearest 0 and farthest from it")
        random_geometries(pool)
        print(f"\n4. Reading noise {READING_NOISE_DEG} deg on the true angles (the fit gets the "
              "nominal readings), seed 000's geometry,\n   -12..+12 step 1.5")
        reading_noise(pool)
    cv2.setNumThreads(1)
    print("\n5. Seed 000's Table 4 (two-view closed form, 0..1 px noise, 6/12/18 deg) beside "
          "ours, seed 000's geometry")
    seed000_table4(table2, bounds)
    print(f"\nTotal {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
