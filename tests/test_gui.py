"""The desktop application, driven as an operator would on the simulated rig (offscreen):
the main window, every wizard end to end, cancel in the middle, a bad image set, the
export dialog, and the screenshots of `rotvis gui --screenshot`."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.gui.main_window import MainWindow
from app.gui.qt import QtCore


@pytest.fixture
def window(qtbot, tmp_path):
    settings = QtCore.QSettings(str(tmp_path / "settings.ini"), QtCore.QSettings.IniFormat)
    settings.setValue("project", str(tmp_path / "project"))
    shown = MainWindow(settings=settings)
    qtbot.addWidget(shown)
    shown.show()
    yield shown
    shown.pool.waitForDone(10000)


def test_the_main_window_says_it_is_simulated(window, tmp_path):
    assert "simulated" in window.windowTitle()
    assert "Simulated rig" in window.rig_label.text()
    assert window.project == tmp_path / "project"
    assert "Nothing calibrated" in window.results.toPlainText()
    assert "started on the simulated rig" in window.log_pane.toPlainText()


def test_intrinsics_from_the_simulated_rig_to_calibration_yaml(window, qtbot, tmp_path):
    wizard = window.open_intrinsics()
    source = wizard.page(0)
    qtbot.mouseClick(source.simulate_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(source.isComplete, timeout=60000)
    assert "simulated" in source.status.text() and source.saved.isChecked()
    wizard.next()
    run = wizard.page(2)
    qtbot.waitUntil(lambda: wizard.currentId() == 3, timeout=120000)
    results = wizard.page(3)
    assert results.table.rowCount() == 1 and results.table.item(0, 0).text() == "main"
    assert "±" in results.table.item(0, 1).text()
    assert (tmp_path / "project" / "calibration.yaml").exists()
    assert "camera_matrix" in window.results.toPlainText()
    assert "simulated" in results.written.text()
    assert run.result is not None


def test_cancel_in_the_middle(window, qtbot):
    from core.jobs import run_job
    from core.twin.scenarios import simulate

    folder = window.project / "set"
    run_job(simulate("intrinsics", folder))
    wizard = window.open_intrinsics()
    wizard.page(0).saved.setChecked(True)
    wizard.page(0).path.setText(str(folder))
    wizard.next()
    run = wizard.page(2)
    run.cancel()
    qtbot.waitUntil(lambda: "Cancelled" in run.status.text() or run.result is not None,
                    timeout=60000)
    assert run.result is None and run.status.text() == "Cancelled."
    assert not run.isComplete()


def test_a_bad_image_set_says_why_in_one_sentence(window, qtbot):
    broken = window.project / "broken"
    broken.mkdir()
    (broken / "imageset.yaml").write_text("rotvis_imageset: 1\nframes: [{image: a.png}]\n")
    wizard = window.open_intrinsics()
    wizard.page(0).saved.setChecked(True)
    wizard.page(0).path.setText(str(broken))
    wizard.next()
    run = wizard.page(2)
    qtbot.waitUntil(lambda: run.status.text() not in ("", "Starting…"), timeout=30000)
    text = run.status.text()
    assert "imageset.yaml" in text and "Traceback" not in text and "\n" not in text
    assert "intrinsics:" in window.log_pane.toPlainText()


def test_live_intrinsics_with_guidance_outliers_and_undistortion(window, qtbot):
    """The simulated operator holds the board; new poses held still are taken
    automatically, the coverage and the hint follow; a view left out is left out."""
    import yaml

    wizard = window.open_intrinsics()
    assert wizard.page(0).live.isChecked() and wizard.page(0).camera.currentText() == "main"
    wizard.next()
    live = wizard.page(1)
    first_hint = live.hint.text()
    assert "reaches the" in first_hint
    qtbot.waitUntil(lambda: len(live.guide.views) >= 12, timeout=120000)
    assert live.view.frames_per_second > 0 and live.hint.text() != first_hint
    assert live.guide.coverage().covered_fraction > 0.9
    manifest = yaml.safe_load(live.manifest.read_text())  # written after every view
    assert len(manifest["frames"]) == len(live.guide.views) and "simulated" in manifest
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 3, timeout=120000)
    results = wizard.page(3)
    true_fx = window.devices.rig.cameras["main"].model.camera_matrix[0, 0]
    fx, fx_std = (float(v) for v in results.table.item(0, 1).text().split(" ± "))
    assert abs(fx - true_fx) < max(4 * fx_std, 0.002 * true_fx)
    assert results.preview_image.image is not None  # the undistorted first view
    views = results.views.count()
    left_out = results.views.item(0).data(QtCore.Qt.UserRole)
    results.views.item(0).setCheckState(QtCore.Qt.Checked)
    qtbot.mouseClick(results.again, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: "left out" in results.views.item(views - 1).text(), timeout=60000)
    saved = yaml.safe_load((window.project / "calibration.yaml").read_text())
    assert saved["cameras"]["main"]["left_out_views"] == [left_out]
    assert left_out not in saved["cameras"]["main"]["per_view_rms_px"]


def test_hardware_over_a_serial_port_and_a_controller_that_does_not_answer(window, qtbot):
    """The hardware dialog connects the pi-gcs driver to the emulated controller on a
    pseudo-terminal (kept in the settings); a port where nothing answers leaves the rig
    as it was, saying why in one sentence."""
    import os

    import yaml

    from devices.pi_gcs_emulator import PiGcsEmulator
    from devices.pty_server import PtyServer

    dialog = window.open_hardware()
    with PtyServer(PiGcsEmulator()) as server:
        dialog.driver.setCurrentText("pi-gcs")
        dialog.port.setCurrentText(server.port)
        dialog.pan.setText("1")
        dialog.tilt.setText("2")
        dialog.stage_box.setChecked(False)
        dialog.accept()
        qtbot.waitUntil(lambda: "Connected" in window.rig_label.text(), timeout=20000)
        assert "pi-gcs on " + server.port in window.rig_label.text()
        assert "simulated" not in window.windowTitle()
        saved = yaml.safe_load(window.settings.value("hardware"))
        assert saved["turntable"]["port"] == server.port
        with qtbot.waitSignal(window.homed, timeout=30000) as homed:
            window.home_button.click()
        assert homed.args == [True] and "homed" in window.log_pane.toPlainText()
        window.devices.turntable.move_to("1", 12.5)
        assert abs(window.devices.turntable.position("1") - 12.5) < 1e-3
    silent_master, silent = os.openpty()  # a port with nothing on the other end
    try:
        dialog = window.open_hardware()
        dialog.driver.setCurrentText("pi-gcs")
        dialog.port.setCurrentText(os.ttyname(silent))
        with qtbot.waitSignal(window.connection_tried, timeout=30000):
            dialog.accept()
    finally:
        os.close(silent_master)
        os.close(silent)
    assert "pi-gcs" in window.rig_label.text()  # still the rig connected before
    assert "Not connected" in window.rig_error.text()
    log = window.log_pane.toPlainText()
    assert "not connected" in log and "Traceback" not in log


def test_screenshots(window, tmp_path):
    from app.gui.launch import save_screenshots

    written = save_screenshots(window, tmp_path)
    assert [p.name for p in written] == ["main_window.png", "intrinsics_wizard.png",
                                         "axes_wizard.png", "offset_wizard.png",
                                         "localize_wizard.png"]
    assert all(p.stat().st_size > 5000 for p in written)


def test_offset_sweep_result_and_alignment_on_the_simulated_rig(window, qtbot, tmp_path):
    """Planned, swept on the simulated turntable, fitted, aligned with the stage."""
    import yaml

    model = window.devices.rig.cameras["main"].model  # as if the intrinsics wizard had run
    (window.project / "calibration.yaml").write_text(yaml.safe_dump({
        "rotvis_calibration": 1, "cameras": {"main": {
            "image_size": list(model.image_size),
            "camera_matrix": model.camera_matrix.tolist(),
            "dist_coeffs": model.dist_coeffs.tolist()}}}))
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.accuracy.setValue(0.05)
    plan.plan()
    assert "expected" in plan.suggestion.text() and plan.stop.value() > 0
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=120000)
    result = wizard.page(2)
    assert "from the pan axis" in result.summary.text()
    written = yaml.safe_load((window.project / "calibration.yaml").read_text())
    assert abs(written["offset"]["distance_mm"] - 82.02) < 0.5
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: result.aligned is not None, timeout=180000)
    assert result.aligned.converged and result.aligned.distance_mm < 0.2
    stage = window.devices.stage
    centre = [stage.position("x"), 0.0, stage.position("z")]  # where it moved the camera
    assert window.devices.rig.turntable.pan.distance_to(centre) < 0.3


def test_localization_capture_locate_and_compare(window, qtbot, tmp_path):
    """Two positions placed, aimed at, captured, located through the axes (the twin's
    true ones, as if the axes wizard had run), drawn (from above: no OpenGL offscreen),
    and compared with a reference distance."""
    import numpy as np
    import yaml


    rig = window.devices.rig
    model = rig.cameras["main"].model
    table = rig.turntable
    (window.project / "calibration.yaml").write_text(yaml.safe_dump({
        "rotvis_calibration": 1, "cameras": {"main": {
            "image_size": list(model.image_size),
            "camera_matrix": model.camera_matrix.tolist(),
            "dist_coeffs": model.dist_coeffs.tolist()}},
        "turntable": {"frame": "main", "pan": table.pan.to_spec(),
                      "tilt": table.tilt.to_spec(), "reading_noise_deg": 0.001}}))
    wizard = window.open_localize()
    capture = wizard.page(0)
    truth = {}
    for count, (name, azimuth) in enumerate((("P01", 40.0), ("P02", -100.0)), start=1):
        capture.azimuth.setValue(azimuth)
        capture.place_target()
        truth[name] = rig.targets["dots"].pose_in_world.apply(
            rig.targets["dots"].target.object_points().mean(axis=0))
        capture.turn()
        qtbot.waitUntil(lambda: "in view" in capture.status.text(), timeout=30000)
        capture.position.setText(name)
        qtbot.mouseClick(capture.capture_button, QtCore.Qt.LeftButton)
        qtbot.waitUntil(lambda n=count: capture.frames == n, timeout=30000)
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=60000)
    positions = wizard.page(2)
    assert positions.table.rowCount() == 2
    for name, real in truth.items():
        assert np.linalg.norm(np.subtract(positions.positions[name]["xyz"], real)) < 0.3
    assert "from above" in positions.notice.text()
    reference = tmp_path / "distances.csv"
    reference.write_text(f"from,to,distance_mm\nP01,P02,"
                         f"{np.linalg.norm(truth['P01'] - truth['P02']):.3f}\n")
    positions.compare(str(reference))
    assert positions.comparison.rowCount() == 1
    assert abs(float(positions.comparison.item(0, 4).text().split()[0])) < 0.3
    saved = yaml.safe_load((window.project / "calibration.yaml").read_text())
    assert set(saved["localization"]["positions"]) == {"P01", "P02"}


def test_rig_and_axes_from_the_simulated_rig(window, qtbot):
    """The whole of seed 001's procedure taken by the simulated rig, fitted, shown."""
    import yaml

    wizard = window.open_axes()
    assert wizard.page(0).isComplete()  # the simulated rig by default
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=300000)
    results = wizard.page(2)
    assert "from perpendicular to pan" in results.summary.text()
    assert results.views.count() == 4
    assert "from above" in results.notice.text()  # offscreen: no OpenGL
    saved = yaml.safe_load((window.project / "calibration.yaml").read_text())
    assert saved["turntable"]["frame"] == "main"
    assert abs(saved["turntable"]["skew_deg"] - 0.155) < 0.02


def test_export_for_opencv_and_ros(window):
    import cv2
    import yaml

    model = window.devices.rig.cameras["main"].model
    (window.project / "calibration.yaml").write_text(yaml.safe_dump({
        "rotvis_calibration": 1, "cameras": {"main": {
            "image_size": list(model.image_size),
            "camera_matrix": model.camera_matrix.tolist(),
            "dist_coeffs": model.dist_coeffs.tolist()}}}))
    window.show_results()
    assert window.export_button.isEnabled()
    dialog = window.open_export()
    assert dialog.export() and "Written" in dialog.status.text()
    stored = cv2.FileStorage(dialog.path.text(), cv2.FILE_STORAGE_READ)
    assert abs(stored.getNode("camera_matrix").mat()[0, 0] - model.camera_matrix[0, 0]) < 1e-6
    dialog.format.setCurrentText("ROS (camera_info)")
    assert dialog.export()
    ros = yaml.safe_load(Path(dialog.path.text()).read_text())
    assert ros["image_width"] == model.image_size[0]
    dialog.path.setText(str(window.project / "no" / "such" / "folder" / "x.yaml"))
    assert not dialog.export() and "does not exist" in dialog.status.text()
