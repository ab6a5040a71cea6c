"""The simulated rig's axes kept with the project: the twin's stage (which carries the
main camera) and turntable stand, after the application is closed and opened again on
the same project, where they were left; a state that cannot be put back makes what
depends on the main camera's place stale, saying why. (The twin forgot its stage on
restart: the camera was back off the axis while the registration and the axes taken
where the alignment had put it stayed valid.)"""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from app.gui.main_window import MainWindow
from app.gui.qt import QtCore
from core.calibration.document import load_calibration
from devices.rig_devices import STATE_FILE


def _reopened(qtbot, tmp_path, window) -> MainWindow:
    """`window` closed, and the application opened again on its settings and project."""
    window.close()
    window.pool.waitForDone(10000)
    settings = QtCore.QSettings(str(tmp_path / "settings.ini"), QtCore.QSettings.IniFormat)
    again = MainWindow(settings=settings)
    qtbot.addWidget(again)
    again.show()
    return again


def test_the_twins_stage_and_turntable_stand_where_they_were_left(window, qtbot, tmp_path):
    devices = window.devices
    devices.stage.move_to("x", -26.5)  # where an alignment puts the main camera
    devices.stage.move_to("z", -77.6)
    devices.turntable.move_to("tilt", 40.0)
    seat = devices.rig_as_it_stands().camera_in_world("main")
    kept = yaml.safe_load((window.project / STATE_FILE).read_text())
    assert kept == {"rotvis_simulated_rig": 1, "turntable": {"pan": 0.0, "tilt": 40.0},
                    "stage": {"x": -26.5, "z": -77.6}}

    again = _reopened(qtbot, tmp_path, window)
    devices = again.devices
    assert devices is not window.devices and again.project == window.project
    assert [devices.stage.position(a) for a in ("x", "z")] == [-26.5, -77.6]
    assert [devices.turntable.position(a) for a in ("pan", "tilt")] == [0.0, 40.0]
    assert not devices.stage.in_motion() and not devices.turntable.in_motion()
    assert np.allclose(devices.camera("main", "wall").shift_mm(), [-26.5, 0.0, -77.6])
    moved = devices.rig_as_it_stands()  # what the twin's scenarios are shown
    assert np.allclose(moved.camera_in_world("main").t, seat.t)
    axis = moved.turntable.pan  # the camera left near the axis, not 82 mm off it
    assert axis.distance_to(np.zeros(3)) < 1.0


def test_a_state_that_cannot_be_restored_makes_the_main_cameras_results_stale(
        window, qtbot, tmp_path, twin_intrinsics):
    table = window.devices.rig.turntable
    twin_intrinsics(turntable={"frame": "main", "pan": table.pan.to_spec(),
                               "tilt": table.tilt.to_spec(), "reading_noise_deg": 0.003})
    window.devices.stage.move_to("x", -26.5)
    (window.project / STATE_FILE).write_text("rotvis_simulated_rig: 1\nstage: {x: -500}\n")

    again = _reopened(qtbot, tmp_path, window)
    assert again.devices.stage.position("x") == 0.0  # put nowhere it cannot be
    turntable = load_calibration(again.project / "calibration.yaml").turntable
    assert turntable.is_stale
    because = turntable.validity.stale_because
    assert because.startswith("the main camera's place on the simulated rig's stage could "
                              "not be restored on ")
    assert "stage.x" in because
    assert "could not be restored" in again.log_pane.toPlainText()
    again.devices.stage.move_to("x", -10.0)  # the file is whole again after a move
    assert yaml.safe_load((again.project / STATE_FILE).read_text())["stage"]["x"] == -10.0


@pytest.mark.parametrize("text", ["{not yaml", "rotvis_simulated_rig: 9\n"])
def test_an_unreadable_state_says_why(window, qtbot, tmp_path, text):
    (window.project / STATE_FILE).write_text(text)
    again = _reopened(qtbot, tmp_path, window)
    assert "the simulated rig's axes could not be restored" in again.log_pane.toPlainText()
    assert again.devices.stage.position("x") == 0.0


def test_a_move_stands_when_its_record_cannot_be_written(window, qtbot, caplog):
    """The project's folder gone: the simulated axis still moves and says where it is,
    the record of it missing is a warning, not the move's failure."""
    import logging
    import shutil

    shutil.rmtree(window.project)
    with caplog.at_level(logging.WARNING, logger="rotvis.devices"):
        assert window.devices.turntable.move_to("pan", 5.0) == pytest.approx(5.0)
    assert window.devices.turntable.position("pan") == pytest.approx(5.0)
    assert any(STATE_FILE in r.getMessage() for r in caplog.records)
