"""Rig extrinsics and registration (seed 001): chain, joint fit, uncertainty, bad input."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from app.cli.main import main
from core.errors import InputError
from core.geometry.kinematics import Pose
from core.procedures.rig import BoardView, fit_rig, register, rotation_error_deg
from core.twin.rig import REGISTER_PLACES, board_facing, default_rig, sees

RIG = default_rig()
MODELS = {name: camera.model for name, camera in RIG.cameras.items()}
BOARD = RIG.targets["board"].target


def _views(rng, noise_px=0.04):  # per coordinate: the rendered rig shots show 0.05 px
    """Rig shots as the twin plans them: the turntable board seen by two cameras at once."""
    aux = [c for c in RIG.cameras if c != "main"]
    views, shot = [], 0
    for pan in np.arange(-180.0, 180.0, 15.0):
        for tilt in (-10.0, 10.0):
            board = RIG.board_in_world("board", pan, tilt)
            seen = [(c, RIG.board_in_camera(c, board)) for c in aux]
            seen = [(c, p) for c, p in seen if sees(MODELS[c], BOARD, p)]
            if len(seen) < 2:
                continue
            for camera, pose in seen:
                uv = MODELS[camera].project(pose.apply(BOARD.object_points()))
                views.append(BoardView(shot, camera, f"{shot}-{camera}",
                                       np.arange(BOARD.point_count),
                                       uv + rng.normal(0, noise_px, uv.shape)))
            shot += 1
    return views


def _truth(camera: str) -> Pose:
    return RIG.camera_in_world(camera).then(RIG.camera_in_world("aux1").inverse())


def test_joint_fit_beats_the_chain_and_knows_its_uncertainty():
    rng = np.random.default_rng(0)
    rig = fit_rig(_views(rng), MODELS, BOARD, "aux1")
    assert sorted(rig.cameras) == ["aux2", "aux3", "aux4"]
    for name, placed in rig.cameras.items():
        rotation = rotation_error_deg(placed.pose, _truth(name))
        translation = np.linalg.norm(placed.pose.t - _truth(name).t)
        assert rotation < 0.02 and translation < 0.1  # the project's figures
        assert rotation < 4 * placed.rotation_std_deg + 1e-4
        assert translation < 4 * placed.translation_std_mm
    chain_error = max(np.linalg.norm(rig.chained[c].t - _truth(c).t) for c in rig.cameras)
    joint_error = max(np.linalg.norm(rig.cameras[c].pose.t - _truth(c).t) for c in rig.cameras)
    assert joint_error < chain_error


def test_a_camera_that_shares_no_shot():
    rng = np.random.default_rng(1)
    views = [v for v in _views(rng) if not (v.camera == "aux3" and
                                            any(w.shot == v.shot and w.camera != "aux3"
                                                for w in _views(np.random.default_rng(1))))]
    views.append(BoardView(999, "aux3", "alone", views[0].ids, views[0].points_px))
    with pytest.raises(InputError, match="aux3 share no shot"):
        fit_rig(views, MODELS, BOARD, "aux1")


def _register_views(places, rng, noise_px: float) -> list[BoardView]:
    """Register shots of the reference board at `places` (offset, lean), projected into
    main and aux1 with `noise_px` of noise."""
    ref = RIG.targets["ref"]
    centre = ref.pose_in_world.apply(ref.target.object_points().mean(axis=0))
    views = []
    for shot, (offset, lean) in enumerate(places):
        board = board_facing(ref.target, centre + offset,
                             0.5 * RIG.camera_in_world("aux1").t + lean)
        for camera in ("main", "aux1"):
            pose = RIG.board_in_camera(camera, board)
            uv = MODELS[camera].project(pose.apply(ref.target.object_points()))
            views.append(BoardView(shot, camera, f"{shot}-{camera}",
                                   np.arange(ref.target.point_count),
                                   uv + rng.normal(0, noise_px, uv.shape)))
    return views


def test_registration():
    ref = RIG.targets["ref"]
    views = _register_views((((0, 0, 0), (0, 0, 0)), ((-50, 20, -80), (350, 0, 0)),
                             ((50, -20, 120), (-400, 150, 0))), np.random.default_rng(2), 0.1)
    main_pose = register(views, MODELS, ref.target, {"aux1": Pose.identity()})
    truth = RIG.camera_in_world("aux1").inverse()  # main at zero is the world
    assert rotation_error_deg(main_pose.pose, truth) < 4 * main_pose.rotation_std_deg + 1e-4
    assert np.linalg.norm(main_pose.pose.t - truth.t) < 4 * main_pose.translation_std_mm


@pytest.fixture(scope="module")
def axes_set(rendered):
    return rendered("axes", 5)


def test_rig_command_on_the_twin(axes_set, shared_detections, tmp_path, capsys):
    out = tmp_path / "calibration.yaml"
    assert main(["rig", str(axes_set), "-o", str(out), "--calib",
                 str(axes_set / "truth.yaml"), "-q"]) == 0
    doc = yaml.safe_load(out.read_text())
    truth = yaml.safe_load((axes_set / "truth.yaml").read_text())
    assert doc["rig_reference"] == "aux1"
    for name in ("aux2", "aux3", "aux4"):
        found = doc["cameras"][name]["pose_in_reference"]
        true = truth["cameras"][name]["pose_in_reference"]
        assert rotation_error_deg(Pose(found["R"], found["t"]), Pose(true["R"], true["t"])) < 0.02
        assert np.linalg.norm(np.subtract(found["t"], true["t"])) < 0.1
    main_pose = doc["main_in_reference"]
    assert main_pose["shots"] == len(REGISTER_PLACES)
    assert np.linalg.norm(np.subtract(main_pose["t"], truth["main_in_reference"]["t"])) < \
        4 * main_pose["translation_std_mm"]
    assert "off the truth by" in capsys.readouterr().out


def test_rig_without_intrinsics(axes_set, tmp_path, capsys):
    assert main(["rig", str(axes_set), "-o", str(tmp_path / "c.yaml"), "-q"]) == 2
    assert "no intrinsics for camera" in capsys.readouterr().err


def test_registration_takes_on_the_intrinsics_uncertainty():
    """aux1's focal length 0.1 % off: the registration moves by about 0.1 % of the
    board's distance from aux1 in depth; given the focal length's sigma, its own sigma
    covers that."""
    from core.calibration.cameras import CameraIntrinsics
    from core.calibration.provenance import Provenance
    from core.geometry.camera import CameraModel

    ref = RIG.targets["ref"]
    views = _register_views(REGISTER_PLACES, np.random.default_rng(0), 0.0)
    aux1 = MODELS["aux1"]
    f_std = 0.001 * aux1.camera_matrix[0, 0]
    wrong = CameraModel(aux1.camera_matrix + np.diag([f_std, f_std, 0]), aux1.dist_coeffs,
                        aux1.image_size)
    calibrated = CameraIntrinsics(name="aux1", model=wrong, focal_std_px=(f_std, f_std),
                                  principal_point_std_px=(0.01, 0.01),
                                  provenance=Provenance.new("a test", simulated=True))
    models = {**MODELS, "aux1": wrong}
    blind = register(views, models, ref.target, {"aux1": Pose.identity()})
    aware = register(views, models, ref.target, {"aux1": Pose.identity()},
                     spreads={"aux1": calibrated.spread()})
    truth = RIG.camera_in_world("aux1").inverse()
    error = np.linalg.norm(aware.pose.t - truth.t)
    assert error > 1.0 and error > 10 * blind.translation_std_mm  # 0.1 % of 1.7 m
    assert 0.5 * error < aware.translation_std_mm < 2 * error
