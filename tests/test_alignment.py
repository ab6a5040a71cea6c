"""Closed-loop alignment on the simulated rig: the offset measured, the stage moved,
measured again, until the optical centre is on the pan axis."""

from __future__ import annotations

import numpy as np
import pytest

from core.errors import DegenerateGeometry
from core.jobs import run_job
from core.procedures.alignment import align
from devices.cameras.twin import TwinLiveCamera
from devices.controllers.sim import sim_stage, sim_turntable


def _rig():
    turntable, stage = sim_turntable(), sim_stage()
    camera = TwinLiveCamera("main", "wall", turntable, {"pan": "pan", "tilt": "tilt"},
                            stage=stage, stage_axes={"x": "x", "z": "z"})
    return turntable, stage, camera


def test_the_loop_puts_the_optical_centre_on_the_axis():
    turntable, stage, camera = _rig()
    wall = camera.rig.targets["wall"].target
    result = run_job(align(turntable, "pan", stage, {"x": "x", "z": "z"}, camera,
                           camera.rig.cameras["main"].model, wall,
                           list(np.arange(-10.0, 10.5, 2.0)), tolerance_mm=0.3,
                           max_steps=4, settle_s=0.0))
    assert result.converged and result.distance_mm <= 0.3
    first = result.log[0]
    true_mm = camera.rig.turntable.pan.distance_to(np.zeros(3))  # before any move
    assert abs(first["distance_mm"] - true_mm) < 4 * first["distance_std_mm"]
    assert 2 <= len(result.log) <= 4  # one move does most of it
    # the truth: how far the moved optical centre now is from the twin's pan axis
    shift = camera.shift_mm()
    assert camera.rig.turntable.pan.distance_to(shift) < 0.3
    true_y = camera.rig.turntable.pan.foot(np.zeros(3))[1]  # what the x-z stage cannot move
    assert abs(first["left_for_the_operator_mm"]["y"] - true_y) < 4 * first["distance_std_mm"]


def test_steps_run_out_and_everything_is_logged():
    turntable, stage, camera = _rig()
    wall = camera.rig.targets["wall"].target
    result = run_job(align(turntable, "pan", stage, {"x": "x", "z": "z"}, camera,
                           camera.rig.cameras["main"].model, wall, [-6.0, -2.0, 2.0, 6.0],
                           tolerance_mm=0.001, max_steps=1, settle_s=0.0))
    assert not result.converged and len(result.log) == 2
    assert result.log[1]["distance_mm"] < result.log[0]["distance_mm"]


def test_a_sweep_that_loses_the_target():
    turntable, stage, camera = _rig()
    with pytest.raises(DegenerateGeometry, match="found in 0 of 3 frames"):
        run_job(align(turntable, "pan", stage, {"x": "x", "z": "z"}, camera,
                      camera.rig.cameras["main"].model, camera.rig.targets["wall"].target,
                      [120.0, 130.0, 140.0], tolerance_mm=0.3, settle_s=0.0))


def test_rotvis_align_on_the_simulated_rig(tmp_path, capsys):
    import yaml

    from app.cli.main import main
    from core.twin.rig import default_rig

    model = default_rig().cameras["main"].model
    calibration = tmp_path / "calibration.yaml"
    calibration.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {"main": {
        "image_size": list(model.image_size), "camera_matrix": model.camera_matrix.tolist(),
        "dist_coeffs": model.dist_coeffs.tolist()}}}))
    sequence = tmp_path / "rig.yaml"
    sequence.write_text(yaml.safe_dump({
        "rotvis_sequence": 1, "settle_s": 0.0,
        "turntable": {"driver": "sim", "axes": {"pan": "pan", "tilt": "tilt"}},
        "targets": {"wall": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15}},
        "cameras": {"main": {"backend": "twin", "target": "wall"}},
        "alignment": {"stage": {"driver": "sim-stage", "axes": {"x": "x", "z": "z"}},
                      "camera": "main", "target": "wall",
                      "pan_deg": {"from": -10, "to": 10, "step": 4}, "tolerance_mm": 0.5,
                      "max_steps": 3}}))
    assert main(["align", str(sequence), "--calib", str(calibration), "-q"]) == 0
    out = capsys.readouterr().out
    assert "aligned: " in out
    log = yaml.safe_load((tmp_path / "alignment_log.yaml").read_text())["measurements"]
    assert abs(log[0]["distance_mm"] - 82.019) < 4 * log[0]["distance_std_mm"]  # the twin's
    assert log[-1]["distance_mm"] < 0.5
