"""Turntable axes from the auxiliary cameras (seed 001): the paper's pipeline and the joint
fit against the twin's truth, on projected corners with known noise."""

from __future__ import annotations

import numpy as np
import pytest

from core.axes import AxisView, direction_error_deg, joint_axes, paper_axes, position_error_mm
from core.errors import DegenerateGeometry
from core.twin.rig import default_rig, sees

RIG = default_rig()
MODELS = {name: camera.model for name, camera in RIG.cameras.items()}
BOARD = RIG.targets["board"].target
AUX = ("aux1", "aux2", "aux3", "aux4")
TO_REFERENCE = RIG.camera_in_world("aux1").inverse()  # world (main at zero) -> aux1
POSES = {c: RIG.camera_in_world(c).then(TO_REFERENCE) for c in AUX}  # T_aux1_cam


def _sweeps(rng, noise_px=0.04, reading_noise_deg=0.003):
    views = {"pan": [], "tilt": []}
    shot = 0
    for name, readings in (("pan", [(float(a), 0.0) for a in np.arange(-180, 180, 10)]),
                           ("tilt", [(0.0, float(b)) for b in np.arange(-40, 41, 5)])):
        for pan, tilt in readings:
            true = (pan + rng.normal(0, reading_noise_deg), tilt + rng.normal(0, reading_noise_deg))
            board = RIG.board_in_world("board", *true)
            for camera in AUX:
                pose = RIG.board_in_camera(camera, board)
                if not sees(MODELS[camera], BOARD, pose):
                    continue
                uv = MODELS[camera].project(pose.apply(BOARD.object_points()))
                views[name].append(AxisView(camera, f"{shot}-{camera}", shot, pan, tilt,
                                            np.arange(BOARD.point_count),
                                            uv + rng.normal(0, noise_px, uv.shape)))
            shot += 1
    return views


def test_joint_fit_meets_the_figures_and_beats_the_paper():
    views = _sweeps(np.random.default_rng(0))
    truth_pan = RIG.turntable.pan.moved(TO_REFERENCE)
    truth_tilt = RIG.turntable.tilt.moved(TO_REFERENCE)
    paper = paper_axes(views["pan"], views["tilt"], MODELS, POSES, BOARD)
    joint = joint_axes(views["pan"] + views["tilt"], MODELS, POSES, BOARD, paper)
    for found, truth in ((joint.pan, truth_pan), (joint.tilt, truth_tilt)):
        assert direction_error_deg(found, truth) < 0.01  # the project's figures
        assert position_error_mm(found, truth) < 0.05
    paper_error = direction_error_deg(paper.tilt, truth_tilt) + position_error_mm(paper.tilt,
                                                                                  truth_tilt)
    joint_error = direction_error_deg(joint.tilt, truth_tilt) + position_error_mm(joint.tilt,
                                                                                  truth_tilt)
    assert joint_error < paper_error
    assert joint.skew_deg == pytest.approx(0.155, abs=0.02)
    assert joint.miss_mm == pytest.approx(2.08, abs=0.1)
    assert joint.pan_std[0] > 0 and joint.tilt_std[1] > 0
    assert len(joint.reading_errors_deg) == len({v.shot for vs in views.values() for v in vs})


def test_a_sweep_that_sees_too_little():
    views = _sweeps(np.random.default_rng(1))
    with pytest.raises(DegenerateGeometry):
        paper_axes(views["pan"], views["tilt"][:2], MODELS, POSES, BOARD)


def test_right_handed_direction_over_a_whole_turn():
    """A sweep all round the circle still gives the axis pointing the readings' way."""
    views = _sweeps(np.random.default_rng(2), reading_noise_deg=0.0)
    paper = paper_axes(views["pan"], views["tilt"], MODELS, POSES, BOARD)
    assert paper.pan.direction @ RIG.turntable.pan.moved(TO_REFERENCE).direction > 0.999


def test_batch_rig_and_axes_on_the_twin(tmp_path, capsys):
    """The rendered axes scenario through rotvis batch: rig, registration, axes in main."""
    import yaml

    from app.cli import main
    from core.jobs import run_job
    from core.kinematics import Axis
    from core.twin.scenarios import simulate

    folder = tmp_path / "axes"
    run_job(simulate("axes", folder, seed=5))
    truth = yaml.safe_load((folder / "truth.yaml").read_text())
    intrinsics = tmp_path / "intrinsics.yaml"  # the true intrinsics, and nothing else
    intrinsics.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {
        name: {k: v for k, v in entry.items() if k != "pose_in_reference"}
        for name, entry in truth["cameras"].items()}}))
    out = tmp_path / "calibration.yaml"
    assert main(["batch", str(folder), "-o", str(out), "--calib", str(intrinsics), "-q"]) == 0
    table = yaml.safe_load(out.read_text())["turntable"]
    assert table["frame"] == "main" and table["in_reference"]["frame"] == "aux1"
    for name in ("pan", "tilt"):
        found = Axis(table[name]["direction"], table[name]["point"])
        real = Axis(truth["turntable"][name]["direction"], truth["turntable"][name]["point"])
        # in main, the registration's 0.05 mm dominates (MATH.md section 3)
        assert direction_error_deg(found, real) < 0.02
        assert position_error_mm(found, real) < 4 * table[name]["point_std_mm"]
    assert table["skew_deg"] == pytest.approx(truth["turntable"]["skew_deg"], abs=0.02)
    assert "turntable axes (joint fit" in capsys.readouterr().out
