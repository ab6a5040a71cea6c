"""The rig's URDF from a calibration of the twin's `full` set (every frame, adjusted
jointly, the steps' starts the truth): the main camera its forward kinematics puts at
random readings is where the twin's truth has it, within the calibration's own σ (the
turntable section's joint covariance of the axes in main), and that σ is honest over
seeded runs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core.calibration.document import Calibration
from core.calibration.placement import main_camera_at
from core.calibration.provenance import ImageSetRef
from core.formats.export import export
from core.jobs import run_job
from core.pipeline.context import RunOptions, StepContext
from core.pipeline.joint import adjust_jointly
from core.pipeline.step import StepResult
from core.twin.projected import projected_set


def _calibrated(seed: int) -> tuple[Calibration, Calibration]:
    """(the joint adjustment's calibration, the truth) of the projected `full` set."""
    made = projected_set("full", seed)
    sections = list(made.truth.sections())
    context = StepContext(made.imageset, ImageSetRef(made.imageset.manifest, "0" * 64),
                          RunOptions())
    result = run_job(adjust_jointly(context, {"steps": StepResult(sections, used=made.frames)},
                                    Calibration().with_results(sections)))
    return Calibration().with_results(result.sections), made.truth


SEEDS = range(5)


@pytest.fixture(scope="module")
def calibrated_seeds() -> dict[int, tuple[Calibration, Calibration]]:
    """`_calibrated` of each of SEEDS (some 10 s of CPU a seed), once for the tests that
    read them (`urdf-truth`: one worker has them)."""
    return {seed: _calibrated(seed) for seed in SEEDS}


def _readings(count: int = 20):
    rng = np.random.default_rng(2026)
    return list(zip(rng.uniform(-170, 170, count), rng.uniform(-40, 40, count), strict=True))


def _whitened(calibrated: Calibration, truth: Calibration, pan_deg: float, tilt_deg: float
              ) -> np.ndarray:
    """The optical centre's error at the readings, whitened by its covariance."""
    pose, covariance = main_camera_at(calibrated, pan_deg, tilt_deg)
    error = pose.t - main_camera_at(truth, pan_deg, tilt_deg)[0].t
    return np.linalg.solve(np.linalg.cholesky(covariance), error)


@pytest.mark.xdist_group("urdf-truth")
def test_the_urdf_puts_the_main_camera_where_the_truth_has_it(calibrated_seeds, tmp_path):
    import yourdfpy

    calibrated, truth = calibrated_seeds[0]
    assert calibrated.turntable.covariance is not None
    path = tmp_path / "rig.urdf"
    export(calibrated, "urdf", path)
    robot = yourdfpy.URDF.load(str(path), load_meshes=False,
                               build_collision_scene_graph=False)
    whitened, errors = [], []
    for pan_deg, tilt_deg in _readings():
        robot.update_cfg({"pan": math.radians(pan_deg), "tilt": math.radians(tilt_deg)})
        at_mm = robot.get_transform("main", "base")[:3, 3] * 1000.0
        pose, covariance = main_camera_at(calibrated, pan_deg, tilt_deg)
        assert np.abs(at_mm - pose.t).max() < 1e-9  # the URDF is the file's own chain
        error = at_mm - main_camera_at(truth, pan_deg, tilt_deg)[0].t
        errors.append(np.linalg.norm(error))
        whitened += list(_whitened(calibrated, truth, pan_deg, tilt_deg))
        stds = np.sqrt(np.diag(covariance))
        assert np.all(np.abs(error) < 3.5 * stds), (pan_deg, tilt_deg, error, stds)
    assert 0.005 < max(errors) < 0.2  # mm: an error there is, and it is small
    assert np.sqrt(np.mean(np.square(whitened))) < 2.0  # the σ is not 2x too small


@pytest.mark.xdist_group("urdf-truth")
def test_the_main_cameras_sigma_at_readings_is_honest_over_seeds(calibrated_seeds):
    """Over five seeds, the whitened error of the optical centre at 20 readings each has
    an RMS a σ twice too small (about 2) or twice too large (about 0.5) would leave."""
    whitened = []
    for seed in SEEDS:
        calibrated, truth = calibrated_seeds[seed]
        for pan_deg, tilt_deg in _readings():
            whitened += list(_whitened(calibrated, truth, pan_deg, tilt_deg))
    assert 0.65 < np.sqrt(np.mean(np.square(whitened))) < 1.5
