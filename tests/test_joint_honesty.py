"""The joint adjustment of a whole rig, on the twin's `full` scenario projected (every
role: intrinsics of five cameras, rig and register shots, pan and tilt sweeps, the offset
sweep and its check after the move, localization), over seeded runs: every class of
reported figure has its error over σ inside 0.8-1.25 (RMS) where it has enough values to
tell, inside 0.5-2 where it has few, and positions' coordinates inside 2σ 90-99 % of the
time; and a later localization through the file's axes takes their joint covariance."""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest

from core.geometry.rotations import rotation_vector
from core.procedures.adjustment.assembly import MOVED_MAIN, PAN, TILT, assemble, pose_key
from core.procedures.adjustment.covariance import covariance
from core.procedures.adjustment.figures import JointFigures
from core.procedures.adjustment.parameters import AXIS
from core.procedures.adjustment.problem import prior_difference
from core.procedures.adjustment.solver import adjust
from core.procedures.axes import direction_error_deg, position_error_mm
from core.twin.projected import DEFAULT_NOISE_PX, projected_set

SEEDS = range(10)
MANY = 60  # values in a class from which its RMS must be within 0.8-1.25


def _solved(seed: int):
    made = projected_set("full", seed)
    truth = made.truth
    computed = {s.address for s in truth.sections()}
    assembled = assemble(made.imageset, made.frames, truth, computed)
    solution = adjust(assembled.problem, assembled.start)
    return made, JointFigures(assembled, solution.state, covariance(assembled.problem,
                                                                     solution)), solution


@pytest.fixture(scope="module")
def solved():
    """The `full` scenario projected and adjusted for each of SEEDS (some 6 s of CPU a
    seed), once for the tests that read them (`joint-honesty`: one worker has them): the
    set, its figures and its solution."""
    return {seed: _solved(seed) for seed in SEEDS}


def _ratios(made, figures) -> dict[str, list[float]]:
    truth, state = made.truth, figures.state
    z = defaultdict(list)
    for name, camera in truth.cameras.items():
        key = f"intrinsics {name}"
        found = state[key].model.camera_matrix
        std = np.sqrt(np.diag(figures.block(key)))
        for k, (i, j) in enumerate(((0, 0), (1, 1), (0, 2), (1, 2))):
            z["intrinsics"].append((found[i, j] - camera.model.camera_matrix[i, j]) / std[k])
    placed = [(pose_key(n), p.pose) for n, p in truth.rig.cameras.items() if n != "aux1"]
    placed.append((pose_key("main"), truth.registration.main.pose))
    for key, real in placed:
        found = figures.pose(key)
        std = np.sqrt(np.diag(found.covariance))
        z["poses' rotation"] += list(rotation_vector(found.pose.R @ real.R.T) / std[:3])
        z["poses' translation"] += list((found.pose.t - real.t) / std[3:])
    for key, real in ((PAN, truth.turntable.axes.pan.axis),
                      (TILT, truth.turntable.axes.tilt.axis)):
        for in_main, written in ((True, real), (False, real.moved(
                truth.registration.main.pose))):
            axis, spread = figures.axis(key, in_main=in_main)
            gap = -prior_difference(AXIS, written, axis)
            z["axes"] += list(gap / np.sqrt(np.diag(spread)))
            _, direction_std, point_std = figures.axis_and_std(key, in_main=in_main)
            z["axes' angle and distance"] += [direction_error_deg(axis, written) / direction_std,
                                              position_error_mm(axis, written) / point_std]
    (skew, skew_std), (miss, miss_std) = figures.skew_and_miss()
    z["skew and miss"] += [(skew - truth.turntable.skew_deg) / skew_std,
                           (miss - truth.turntable.miss_distance_mm) / miss_std]
    value, spread = figures.offset()
    real = truth.offset.figures
    expected = np.concatenate([[real.distance_mm, real.azimuth_deg], real.move_camera_mm])
    gap = (value - expected) / np.sqrt(np.diag(spread))
    z["offset distance"].append(gap[0])
    z["offset move"] += list(gap[2:])
    if MOVED_MAIN in state:
        value, spread = figures.offset(moved=True)
        z["after the move"].append((value[0] - made.distance_after_move_mm)
                                   / np.sqrt(spread[0, 0]))
    target = made.imageset.targets["dots"]
    centre = target.object_points().mean(axis=0)
    names = sorted(truth.localization.positions)
    xyz, spread = figures.positions_and_covariance({n: centre for n in names})
    std = np.sqrt(np.diag(spread))
    for k, name in enumerate(names):
        z["positions"] += list((xyz[name] - truth.localization.positions[name].xyz_mm)
                               / std[3 * k:3 * k + 3])
    return z


@pytest.mark.xdist_group("joint-honesty")
def test_every_sigma_of_the_joint_adjustment_is_honest(solved):
    z = defaultdict(list)
    for made, figures, _ in solved.values():
        for key, values in _ratios(made, figures).items():
            z[key] += values
    report = {key: (len(v), float(np.sqrt(np.mean(np.square(v)))), float(np.max(np.abs(v))))
              for key, v in z.items()}
    for key, (count, rms, largest) in report.items():
        low, high = (0.8, 1.25) if count >= MANY else (0.5, 2.0)
        assert low < rms < high, f"{key}: RMS error/σ {rms:.2f} over {count} ({report})"
        assert largest < 4.5, f"{key}: an error of {largest:.1f}σ ({report})"
    inside = np.mean(np.abs(z["positions"]) < 2)
    assert 0.90 <= inside <= 0.99, f"{100 * inside:.0f} % of position coordinates in 2σ"



@pytest.mark.xdist_group("joint-honesty")
def test_the_sigmas_predicted_before_any_image_are_those_the_adjustment_writes(solved):
    """A plan's prediction (`core.planning.prediction`: its frames projected without noise,
    the covariance in expectation) against the one-sigmas the joint adjustment writes for
    the same frames with noise, seed by seed: for every figure, the RMS over SEEDS of
    written over predicted within 0.85-1.15 (one seed's written σ is itself an estimate,
    spread by some 10-30 %); and the σ written over the one the prediction says it will
    be written at most 19 times in 20 (`Prediction.written_at_most`) 2 to 10 % of the
    time over every figure and seed."""
    from core.planning.noises import Noises
    from core.planning.prediction import predict, written
    from core.planning.sigmas import sigmas

    ratios, over = defaultdict(list), []
    for seed, (made, figures, solution) in solved.items():
        clean = projected_set("full", seed, noise_px=0.0)
        predicted = predict(clean.imageset, clean.frames, clean.truth,
                            Noises(DEFAULT_NOISE_PX, made.truth.turntable.reading_noise_deg))
        computed = {s.address for s in made.truth.sections()}
        achieved = sigmas(written(made.truth, computed, figures, solution, made.frames))
        assert set(achieved) == set(predicted.sigmas)
        for name, sigma in predicted.sigmas.items():
            ratios[name].append(achieved[name].value / sigma.value)
            over.append(achieved[name].value > predicted.written_at_most(name))
    report = {name: round(float(np.sqrt(np.mean(np.square(r)))), 3)
              for name, r in ratios.items()}
    assert len(report) > 50 and all(0.85 < r < 1.15 for r in report.values()), report
    assert 0.02 <= np.mean(over) <= 0.10, f"{100 * np.mean(over):.1f} % over"

def test_the_offset_sweep_alone_is_honest_though_the_held_tilt_stage_moves():
    """The offset as the application's wizard makes it: the sweep and its check after the
    move with the main camera's intrinsics given (true here, held), and no tilt axis. The
    twin's tilt stage, held at 0 and not read, moves by the readings' noise at every shot
    (0.003°, about 0.08 px in the image), and this adjustment has no unknown for it: here
    the model-based σ of the move along the pan axis is about 8 times too small, and of
    its x 3 times too large (that motion raises the corner noise it estimates). The
    cluster-robust σ takes the motion in: over 60 seeds the distance's, the move's and
    the distance left after the move's error over σ have an RMS within 0.8-1.25."""
    z = defaultdict(list)
    for seed in range(60):
        made = projected_set("offset", seed)
        assembled = assemble(made.imageset, made.frames, made.truth, {"offset"})
        assert not assembled.has_tilt and not assembled.problem.priors
        solution = adjust(assembled.problem, assembled.start)
        figures = JointFigures(assembled, solution.state,
                               covariance(assembled.problem, solution))
        real = made.truth.offset.figures
        value, spread = figures.offset()
        gap = (value - np.concatenate([[real.distance_mm, real.azimuth_deg],
                                       real.move_camera_mm])) / np.sqrt(np.diag(spread))
        z["distance"].append(gap[0])
        z["move"] += list(gap[2:])
        value, spread = figures.offset(moved=True)
        z["after the move"].append((value[0] - made.distance_after_move_mm)
                                   / np.sqrt(spread[0, 0]))
    report = {key: round(float(np.sqrt(np.mean(np.square(v)))), 2) for key, v in z.items()}
    assert all(0.8 < rms < 1.25 for rms in report.values()), report


@pytest.mark.xdist_group("joint-honesty")
def test_a_later_localization_takes_the_axes_joint_covariance(solved):
    """The axes in main with the main camera's intrinsics, as calibration.yaml keeps them
    (their joint covariance), are one prior of a later localization; its positions come
    out as certain as in the adjustment of the whole set, where the same frames were."""
    from core.calibration.cameras import DISTORTION_PARAMETERS, CameraIntrinsics
    from core.calibration.covariance import NamedCovariance
    from core.calibration.document import Calibration
    from core.calibration.provenance import Provenance
    from core.calibration.turntable import AxesInFrame, AxisEstimate, TurntableSection
    from core.pipeline.joint import axes_covariance

    made, whole, _ = solved[3]
    stamp = {"provenance": Provenance.new("test", simulated=True)}
    intrinsics = whole.state["intrinsics main"]
    names = tuple(DISTORTION_PARAMETERS[int(n[1:])] if n.startswith("d") else n
                  for n in intrinsics.free)
    camera = CameraIntrinsics(name="main", model=intrinsics.model, covariance=NamedCovariance(
        names, whole.block("intrinsics main")), **stamp)
    axes = AxesInFrame("main", AxisEstimate(whole.axis(PAN, in_main=True)[0]),
                       AxisEstimate(whole.axis(TILT, in_main=True)[0]))
    table = TurntableSection(axes=axes, covariance=axes_covariance(whole), **stamp)
    given = Calibration().with_results([camera, table])
    later = [(f, d) for f, d in made.frames if f.role == "localize"]
    assembled = assemble(made.imageset, later, given, {"localization"})
    assert [p.keys for p in assembled.problem.priors] == [(PAN, TILT, "intrinsics main")]
    solution = adjust(assembled.problem, assembled.start)
    figures = JointFigures(assembled, solution.state, covariance(assembled.problem, solution))
    centre = made.imageset.targets["dots"].object_points().mean(axis=0)
    names = sorted(made.truth.localization.positions)
    _, alone = figures.positions_and_covariance({n: centre for n in names})
    _, together = whole.positions_and_covariance({n: centre for n in names})
    ratio = np.sqrt(np.diag(alone) / np.diag(together))
    assert 0.8 < np.sqrt(np.mean(ratio ** 2)) < 1.25, ratio


def test_frames_that_do_not_tie_together_keep_the_steps_results():
    """The main camera's offset sweep in a set of the auxiliary cameras' rig shots, with
    nothing placing the main camera among them (no registration): the steps' results
    stand as they are, with one warning that says why."""
    from core.calibration.document import Calibration
    from core.calibration.provenance import ImageSetRef
    from core.jobs import run_job
    from core.pipeline.context import RunOptions, StepContext
    from core.pipeline.joint import adjust_jointly
    from core.pipeline.step import StepResult

    made = projected_set("full", 0)
    truth = made.truth
    sections = [truth.rig, truth.offset, *truth.cameras.values()]
    used = [(f, d) for f, d in made.frames if f.role in ("rig", "offset")]
    context = StepContext(made.imageset, ImageSetRef(made.imageset.manifest, "0" * 64),
                          RunOptions())
    result = run_job(adjust_jointly(context, {"steps": StepResult(sections, used=used)},
                                    Calibration().with_results(sections)))
    assert result.sections == sections
    [warning] = result.warnings
    assert warning.startswith("the joint adjustment could not be made (") and \
        "the joint adjustment needs" in warning and \
        warning.endswith("the steps' own fits are kept")


def test_the_adjustment_sees_only_what_the_steps_computed_or_took():
    """An offset sweep run over a file that also holds a turntable the offset step never
    took (stale, or from another rig): the adjustment does not lean on it."""
    from dataclasses import replace

    from core.calibration.document import Calibration
    from core.calibration.provenance import ImageSetRef, Provenance
    from core.calibration.turntable import AxesInFrame, AxisEstimate, TurntableSection
    from core.geometry.kinematics import Pose
    from core.jobs import run_job
    from core.pipeline.context import RunOptions, StepContext
    from core.pipeline.joint import adjust_jointly
    from core.pipeline.step import StepResult

    made = projected_set("offset", 1)
    truth = made.truth
    camera = truth.cameras["main"]
    offset = replace(truth.offset, provenance=Provenance.new("test", simulated=True,
                                                             inputs=(camera.provenance.id,)))
    pan = truth.offset.figures.axis_in_camera  # the twin's, in main
    elsewhere = pan.moved(Pose(np.eye(3), [5.0, 0.0, 0.0]))  # 5 mm off, and sure of it
    other = TurntableSection(axes=AxesInFrame("main", AxisEstimate(elsewhere, 1e-4, 1e-3)),
                             provenance=Provenance.new("another rig", simulated=True))
    used = [(f, d) for f, d in made.frames if f.role == "offset"]
    context = StepContext(made.imageset, ImageSetRef(made.imageset.manifest, "0" * 64),
                          RunOptions())
    result = run_job(adjust_jointly(context, {"offset": StepResult([offset], used=used)},
                                    Calibration().with_results([camera, other, offset])))
    [found] = result.sections
    assert abs(found.figures.distance_mm - truth.offset.figures.distance_mm) < \
        4 * found.figures.distance_std_mm < 1.0


def test_axes_without_a_registration_stay_in_aux1():
    """Rig and axis sweeps without register shots or a registration: the axes come out
    in aux1 (nothing places the main camera), as the axes step gives them."""
    from dataclasses import replace

    from core.calibration.document import Calibration
    from core.calibration.provenance import ImageSetRef
    from core.calibration.turntable import AxesInFrame, AxisEstimate
    from core.jobs import run_job
    from core.pipeline.context import RunOptions, StepContext
    from core.pipeline.joint import adjust_jointly
    from core.pipeline.step import StepResult

    made = projected_set("axes", 2)
    truth = made.truth
    into_aux1 = truth.registration.main.pose
    axes = AxesInFrame("aux1", *(AxisEstimate(getattr(truth.turntable.axes, name).axis.moved(
        into_aux1)) for name in ("pan", "tilt")))
    table = replace(truth.turntable, axes=axes, in_reference=axes)
    sections = [*truth.cameras.values(), truth.rig, table]
    used = [(f, d) for f, d in made.frames if f.role in ("rig", "axis-pan", "axis-tilt")]
    context = StepContext(made.imageset, ImageSetRef(made.imageset.manifest, "0" * 64),
                          RunOptions())
    result = run_job(adjust_jointly(context, {"steps": StepResult(sections, used=used)},
                                    Calibration().with_results(sections)))
    assert not result.warnings
    found = next(s for s in result.sections if s.address == "turntable")
    assert found.method == "adjustment" and found.frame == "aux1" and found.covariance is None
    assert found.axes.pan.direction_std_deg > 0


def test_a_position_whose_dots_are_found_better_keeps_the_sigma_its_readings_give():
    """A localized position's σ is mostly its shots' reading errors (local unknowns of its
    cluster, with the readings' noise as their prior). Where its dots are found three
    times better than the rest of their noise group (a near position on the twin's
    renders), its image's residual variance is a tenth of the group's; that scales its
    dots' part of the σ, not its readings' part: P01's σ stays within 0.85-1.1 of what
    the same frames with its group's noise give (scaled as a whole, it came out 0.46
    of it)."""
    from dataclasses import replace

    from core.planning.prediction import written
    from core.planning.sigmas import sigmas

    clean = projected_set("full", 0, noise_px=0.0)
    computed = {s.address for s in clean.truth.sections()}
    rng = np.random.default_rng(11)
    found = {}
    for better in (1.0, 0.3):
        frames = [(f, replace(d, points_px=d.points_px + rng.normal(
            0.0, 0.005 * (better if f.position == "P01" else 1.0), d.points_px.shape)))
            for f, d in clean.frames]
        assembled = assemble(clean.imageset, frames, clean.truth, computed)
        solution = adjust(assembled.problem, assembled.start)
        figures = JointFigures(assembled, solution.state,
                               covariance(assembled.problem, solution))
        found[better] = sigmas(written(clean.truth, computed, figures, solution, frames))
    ratio = found[0.3]["positions.P01_mm"].value / found[1.0]["positions.P01_mm"].value
    assert 0.85 < ratio < 1.1, ratio
