"""The desktop application, driven as an operator would on the simulated rig (offscreen):
the main window, every wizard end to end, cancel in the middle, a bad image set, the
export dialog, and the screenshots of `rotvis gui --screenshot`."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.gui.qt import QtCore, QtWidgets
from tests.conftest import intrinsics_wizard_on, simulated_intrinsics_source


def test_the_main_window_says_it_is_simulated(window, tmp_path):
    assert "simulated" in window.windowTitle()
    assert "Simulated rig" in window.rig_label.text()
    assert window.project == tmp_path / "project"
    assert "Nothing calibrated" in window.results.toPlainText()
    assert "started on the simulated rig" in window.log_pane.toPlainText()


def test_intrinsics_from_the_simulated_rig_to_calibration_yaml(window, qtbot, tmp_path):
    wizard = window.open_intrinsics()
    source = simulated_intrinsics_source(wizard, qtbot)
    assert "simulated" in source.status.text() and source.saved.isChecked()
    wizard.next()
    run = wizard.page(2)
    qtbot.waitUntil(lambda: wizard.currentId() == 3, timeout=120000)
    results = wizard.page(3)
    assert results.table.rowCount() == 1 and results.table.item(0, 0).text() == "main"
    assert "±" in results.table.item(0, 1).text()
    assert (tmp_path / "project" / "calibration.yaml").exists()
    shown = window.results.toPlainText()  # every figure as the command line prints it
    assert "camera main: 1224x1025 [from simulated images (the digital twin)]" in shown
    assert f"fx: {results.table.item(0, 1).text()}" in shown
    assert "simulated" in results.written.text()
    assert run.result is not None
    import yaml

    saved = yaml.safe_load((tmp_path / "project" / "calibration.yaml").read_text())
    found = saved["cameras"]["main"]
    truth = next((tmp_path / "project" / "sets").glob("*/truth.yaml"))
    true = yaml.safe_load(truth.read_text())["cameras"]["main"]["camera_matrix"]
    sigmas = found["focal_std_px"] + found["principal_point_std_px"]
    for (i, j), sigma in zip(((0, 0), (1, 1), (0, 2), (1, 2)), sigmas, strict=True):
        assert abs(found["camera_matrix"][i][j] - true[i][j]) < 4 * sigma  # the twin's truth
    export = wizard.button(QtWidgets.QWizard.CustomButton1)
    assert export.isVisible()  # the last page offers the export dialog
    export.click()
    assert wizard.export_dialog.camera.currentText() == "main"


def test_cancel_in_the_middle(window, qtbot, small_intrinsics):
    wizard = intrinsics_wizard_on(window, small_intrinsics)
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
    wizard = intrinsics_wizard_on(window, broken)
    run = wizard.page(2)
    qtbot.waitUntil(lambda: run.status.text() not in ("", "Starting…"), timeout=30000)
    text = run.status.text()
    assert "imageset.yaml" in text and "Traceback" not in text and "\n" not in text
    assert "intrinsics:" in window.log_pane.toPlainText()


def test_an_image_set_with_missing_files_calibrates_the_rest_and_says_which(window, qtbot,
                                                                            small_intrinsics):
    from tests.conftest import copied

    folder = copied(small_intrinsics, window.project)
    missing = sorted((folder / "img").glob("*.png"))[2]
    missing.unlink()
    wizard = intrinsics_wizard_on(window, folder / "imageset.yaml")
    qtbot.waitUntil(lambda: wizard.currentId() == 3, timeout=120000)
    results = wizard.page(3)
    assert results.table.item(0, 6).text() == "14"  # the other views calibrated
    assert missing.name in results.warnings.text() and "Traceback" not in results.warnings.text()
    assert any("warning:" in line and missing.name in line
               for line in window.log_pane.toPlainText().splitlines())


@pytest.mark.small_rig
def test_the_simulated_rig_is_the_rig_the_window_was_given(window, qtbot):
    """A window given a rig of its own (as `rotvis gui --rig` gives it; here the built-in
    rig at half its resolution) simulates that rig: the intrinsics wizard's rendered set is
    of its main camera, and carries it as its rig.yaml."""
    import cv2
    import yaml

    assert window.devices.rig.cameras["main"].model.image_size == (612, 512)
    simulated_intrinsics_source(window.open_intrinsics(), qtbot)
    [folder] = (window.project / "sets").iterdir()
    manifest = yaml.safe_load((folder / "imageset.yaml").read_text())
    image = cv2.imread(str(folder / manifest["frames"][0]["image"]), cv2.IMREAD_UNCHANGED)
    assert image.shape == (512, 612)
    carried = yaml.safe_load((folder / "rig.yaml").read_text())["cameras"]["main"]
    assert carried["image_size"] == [612, 512]


@pytest.mark.small_rig
def test_live_intrinsics_with_guidance_outliers_and_undistortion(window, qtbot):
    """The simulated operator holds the board; new poses held still are taken
    automatically, the coverage and the hint follow; the focal lengths' budget says
    whether the views meet the requirement and which view to take next; a view left out
    is left out."""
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
    live.automatic.setChecked(False)  # the views stay as they are: the budget of these
    live.requirement.setValue(1)  # a requirement these views do not meet: the next view
    qtbot.waitUntil(lambda: live.advice is not None and live.advice.limit_ppm == 1
                    and live.advice.views == len(live.guide.views), timeout=60000)
    assert not live.advice.met and live.advice.next_ppm < live.advice.written_ppm
    assert "The view that lowers it most: the board at the " in live.budget_note.text()
    live.requirement.setValue(100000)
    qtbot.waitUntil(lambda: live.advice.limit_ppm == 100000, timeout=60000)
    assert live.advice.met and "the 100000 ppm asked is met" in live.budget_note.text()
    live.writer.waitForDone()  # each view written off the UI thread, in order
    manifest = yaml.safe_load(live.manifest.read_text())  # written after every view
    assert len(manifest["frames"]) == len(live.guide.views) and "simulated" in manifest
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 3, timeout=120000)
    results = wizard.page(3)
    true_fx = window.devices.rig.cameras["main"].model.camera_matrix[0, 0]
    fx, fx_std = (float(v.removesuffix(" px"))
                  for v in results.table.item(0, 1).text().split(" ± "))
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

    from devices.emulators.pi_gcs import PiGcsEmulator
    from devices.emulators.pty_server import PtyServer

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
    assert "pi-gcs" in window.rig_label.text()  # still the rig connected before, open
    assert window.devices.turntable._line._port.is_open  # not closed under its users
    assert "Not connected" in window.rig_error.text()
    wizard = window.open_localize()  # its devices stay while it is open
    with qtbot.waitSignal(window.connection_tried) as tried:
        window.connect_hardware(window.devices.config)
    assert tried.args == [False] and "close it first" in window.rig_error.text()
    wizard.reject()
    assert not window.open_wizards
    log = window.log_pane.toPlainText()
    assert "not connected" in log and "Traceback" not in log


def test_screenshots(window, tmp_path):
    from app.gui.launch import save_screenshots

    written = save_screenshots(window, tmp_path)
    assert [p.name for p in written] == ["main_window.png", "intrinsics_wizard.png",
                                         "axes_wizard.png", "offset_wizard.png",
                                         "localize_wizard.png"]
    assert all(p.stat().st_size > 5000 for p in written)


def test_offset_sweep_result_and_alignment_on_the_simulated_rig(window, qtbot,
                                                                twin_intrinsics):
    """Planned, swept on the simulated turntable, fitted, aligned with the stage."""
    import yaml

    twin_intrinsics()
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.accuracy.setValue(0.1)
    with qtbot.waitSignal(plan.planned, timeout=60000):
        plan.plan()
    assert "expected" in plan.suggestion.text() and plan.stop.value() > 0
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=120000)
    result = wizard.page(2)
    assert "from the pan axis" in result.summary.text()
    written = yaml.safe_load((window.project / "calibration.yaml").read_text())
    offset = written["offset"]
    assert abs(offset["distance_mm"] - 82.019) < 4 * offset["distance_std_mm"]  # the twin's
    assert not result.align_button.isHidden() and result.verify_button.isHidden()
    assert result.instructions.isHidden()  # a motorized stage: no hand moves to describe
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: result.aligned is not None, timeout=180000)
    assert result.aligned.converged and result.aligned.distance_mm < 0.2
    stage = window.devices.stage
    centre = [stage.position("x"), 0.0, stage.position("z")]  # where it moved the camera
    assert window.devices.rig.turntable.pan.distance_to(centre) < 0.3
    # the verification plot: one point (± 1 sigma) per step of the loop, and the tolerance
    log = result.aligned.log
    steps, distances = result.verification_points.getData()
    assert len(log) >= 2 and list(steps) == [e["step"] for e in log]
    assert list(distances) == pytest.approx([e["distance_mm"] for e in log])
    assert list(result.error_bars.opts["top"]) == pytest.approx(
        [e["distance_std_mm"] for e in log])
    assert result.tolerance_line.value() == pytest.approx(0.2)
    assert distances[-1] <= result.tolerance_line.value() < distances[0]


def test_localization_capture_locate_and_compare(window, qtbot, tmp_path, twin_intrinsics):
    """Two positions placed, aimed at, planned (the shots each needs for 0.02 mm, and
    how many are taken), captured, located through the axes (the twin's true ones, as if
    the axes wizard had run), drawn (from above: no OpenGL offscreen), and compared with
    a reference distance."""
    import numpy as np
    import yaml


    rig = window.devices.rig
    table = rig.turntable
    twin_intrinsics(turntable={"frame": "main", "pan": table.pan.to_spec(),
                               "tilt": table.tilt.to_spec(), "reading_noise_deg": 0.001})
    wizard = window.open_localize()
    capture = wizard.page(0)
    capture.accuracy.setValue(0.02)
    truth = {}
    for count, (name, azimuth) in enumerate((("P01", 40.0), ("P02", -100.0)), start=1):
        capture.azimuth.setValue(azimuth)
        capture.place_target()
        truth[name] = rig.targets["dots"].pose_in_world.apply(
            rig.targets["dots"].target.object_points().mean(axis=0))
        capture.turn()
        qtbot.waitUntil(lambda: "in view" in capture.status.text(), timeout=30000)
        capture.position.setText(name)
        qtbot.waitUntil(lambda: capture.position_plan is not None, timeout=30000)
        plan = capture.position_plan  # the shots this position needs for the accuracy
        assert plan.met and plan.shots > 1 and \
            f"{plan.shots} shots of this position reach 0.02 mm" in capture.plan_note.text()
        qtbot.mouseClick(capture.capture_button, QtCore.Qt.LeftButton)
        qtbot.waitUntil(lambda n=count: capture.frames == n, timeout=30000)
        assert f"{name} has 1 of them." in capture.plan_note.text()
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=60000)
    positions = wizard.page(2)
    assert positions.table.rowCount() == 2
    for name, real in truth.items():
        assert np.linalg.norm(positions.positions[name].xyz_mm - real) < 0.3
    assert "from above" in positions.notice.text()
    reference = tmp_path / "distances.csv"
    reference.write_text("from,to,distance_mm\nP01,P09,500.0\n")
    positions.compare(str(reference))  # a position never measured: said
    assert "P09" in positions.comparison_note.text()
    reference.write_text(f"from,to,distance_mm\nP01,P02,"
                         f"{np.linalg.norm(truth['P01'] - truth['P02']):.3f}\n")
    positions.compare(str(reference))
    assert positions.comparison_note.text() == ""  # no longer true, no longer said
    assert positions.comparison.rowCount() == 1
    assert abs(float(positions.comparison.item(0, 4).text().split()[0])) < 0.3
    saved = yaml.safe_load((window.project / "calibration.yaml").read_text())
    assert set(saved["localization"]["positions"]) == {"P01", "P02"}


@pytest.mark.small_rig
def test_rig_and_axes_from_the_simulated_rig(window, qtbot, twin_intrinsics):
    """The whole of seed 001's procedure taken by the simulated rig, fitted, shown; the
    main camera's intrinsics calibrated before are kept (the auxiliary cameras' come from
    the set's own views, and the log says so)."""
    import yaml

    twin_intrinsics(names=("main",))
    given = yaml.safe_load((window.project / "calibration.yaml").read_text())["cameras"]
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
    assert saved["cameras"]["main"]["camera_matrix"] == given["main"]["camera_matrix"]
    assert set(saved["cameras"]) == {"main", "aux1", "aux2", "aux3", "aux4"}
    assert ("the intrinsics of aux1, aux2, aux3, aux4 are calibrated from the set's own views"
            in window.log_pane.toPlainText())


def test_export_for_opencv_and_ros(window, twin_intrinsics):
    import cv2
    import yaml

    model = window.devices.rig.cameras["main"].model
    twin_intrinsics()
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


def test_kalibr_export_after_intrinsics_of_the_model_without_k3_in_the_wizard(
        window, qtbot, small_intrinsics):
    """The intrinsics wizard offers the command line's distortion models; with the default
    (k3 free) the Kalibr export is refused, naming the wizard and the model to choose;
    with the model without k3 it is written, four radtan coefficients."""
    import yaml

    def calibrated(model: str):
        wizard = window.open_intrinsics()
        source = wizard.page(0)
        assert [source.model.itemData(i) for i in range(source.model.count())] == [
            "standard", "radtan", "rational"]  # those of rotvis intrinsics --model
        source.model.setCurrentIndex(source.model.findData(model))
        source.saved.setChecked(True)
        source.path.setText(str(small_intrinsics))
        wizard.next()
        qtbot.waitUntil(lambda: wizard.currentId() == 3, timeout=120000)
        wizard.accept()
        dialog = window.open_export()
        dialog.format.setCurrentIndex(dialog.format.findData("kalibr"))
        return dialog

    refused = calibrated("standard")
    assert not refused.export()
    said = refused.status.text()
    assert "has no k3" in said and "Camera intrinsics wizard" in said
    assert "the distortion model without k3" in said and "--model" not in said
    assert not Path(refused.path.text()).exists()

    dialog = calibrated("radtan")
    assert dialog.export(), dialog.status.text()
    camchain = yaml.safe_load(Path(dialog.path.text()).read_text())
    assert camchain["cam0"]["distortion_model"] == "radtan"
    assert len(camchain["cam0"]["distortion_coeffs"]) == 4
    written = yaml.safe_load((window.project / "calibration.yaml").read_text())
    assert written["cameras"]["main"]["distortion_model"] == "radtan"


def test_menus_report_language_and_the_dialogs(window, qtbot, tmp_path, twin_intrinsics):
    """The report beside the calibration, the language kept for the next start, and the
    main window's dialogs photographed as the documentation tour does."""

    from app.gui import i18n
    from app.gui.launch import tour_main_window

    assert not window.report_button.isEnabled()  # nothing calibrated yet
    model = window.devices.rig.cameras["main"].model
    twin_intrinsics()
    window.show_results()
    report = window.write_report(open_it=False)
    assert report == window.project / "report.html"
    assert f"{model.camera_matrix[0, 0]:.1f}"[:5] in report.read_text()
    (window.project / "calibration.yaml").write_text("rotvis_calibration: [")
    assert window.write_report(open_it=False) is None
    assert "Report not written" in window.statusBar().currentMessage()
    try:
        window.choose_language("zh_CN")
        assert window.settings.value(i18n.SETTING_KEY) == "zh_CN"
        assert window.open_target_screen().windowTitle() != "Show a target on a screen"
    finally:
        window.choose_language("en")
        i18n.remove_translators()
    shots = tour_main_window(window, tmp_path)
    assert [p.name for p in shots] == ["main_window.png", "hardware_dialog.png",
                                       "target_screen_dialog.png", "export_dialog.png",
                                       "guide.png"]
    export = window.open_export()  # the calibration is broken: it says so, and where
    assert "not valid YAML" in export.status.text() and "calibration.yaml" in export.status.text()
    assert all(p.stat().st_size > 3000 for p in shots)


@pytest.mark.small_rig
def test_offset_on_a_pi_controller_with_a_manual_stage(window, qtbot, pi_controller,
                                                       twin_intrinsics):
    """The sweep turns the pi-gcs controller (its axis "1") on a real serial port; the
    twin's camera sees the wall board at its angles; the distance is found, and with no
    motorized stage the operator is told how far and which way to move the camera, then
    Verify sweeps again and adds a point to the verification plot."""
    import numpy as np
    import yaml

    twin_intrinsics()
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.accuracy.setValue(0.1)
    with qtbot.waitSignal(plan.planned, timeout=60000):
        plan.plan()
    assert "expected" in plan.suggestion.text()
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=180000)
    written = yaml.safe_load((window.project / "calibration.yaml").read_text())["offset"]
    assert abs(written["distance_mm"] - 82.02) < 0.5
    sweep_folder = wizard.page(1).folder  # a new set of the project's
    assert sweep_folder.parent == window.project / "sets"
    sweep = yaml.safe_load((sweep_folder / "imageset.yaml").read_text())
    assert "simulated" in sweep  # the twin's camera: simulated images, whatever turned it
    assert [f["pan_deg"] for f in sweep["frames"]] == pytest.approx(plan.angles(), abs=1e-3)
    result = wizard.page(2)
    assert result.align_button.isHidden() and not result.verify_button.isHidden()
    assert not result.instructions.isHidden()
    text = result.instructions.text()
    true_move = window.devices.rig.turntable.pan.foot(np.zeros(3))  # camera at pan 0
    x_words = "to the right" if true_move[0] > 0 else "to the left"
    z_words = "forward" if true_move[2] > 0 else "backward"
    for shown, words, true_mm in ((written["move_camera_mm"][0], x_words, true_move[0]),
                                  (written["move_camera_mm"][2], z_words, true_move[2])):
        assert f"{abs(shown):.3f} mm {words}" in text
        assert abs(abs(shown) - abs(true_mm)) < 0.5
    assert "Verify" in text
    (steps, distances) = result.verification_points.getData()
    assert list(steps) == [0] and distances[0] == pytest.approx(written["distance_mm"])
    qtbot.mouseClick(result.verify_button, QtCore.Qt.LeftButton)
    assert not result.verify_button.isEnabled()  # one sweep at a time, and no going back
    assert not wizard.button(QtWidgets.QWizard.BackButton).isEnabled()  # to start another
    qtbot.waitUntil(lambda: len(result.history) == 2, timeout=120000)
    steps, distances = result.verification_points.getData()
    assert list(steps) == [0, 1]
    assert abs(distances[1] - 82.02) < 0.5  # nothing moved the camera: the same distance
    assert result.tolerance_line.value() == pytest.approx(result.tolerance.value())
    assert "check 1" in result.alignment.item(result.alignment.count() - 1).text()


@pytest.mark.small_rig
def test_the_controller_stops_answering_in_the_middle_of_the_sweep(window, qtbot,
                                                                  pi_controller, twin_intrinsics):
    """The cable pulled after a few frames: one sentence naming the device, no trace;
    the frames taken so far stay in the image set on disk."""
    import re

    import yaml

    twin_intrinsics()
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.start.setValue(-10)
    plan.stop.setValue(10)
    plan.step.setValue(1)
    wizard.next()
    measure = wizard.page(1)
    from app.gui.wizards.job_page import BAR_STEPS
    from core.jobs import ACQUIRING

    # 4 of the 21 frames taken (the bar: the whole job's, the sweep its first share)
    qtbot.waitUntil(lambda: measure.bar.value() >= round(4 / 21 * ACQUIRING * BAR_STEPS),
                    timeout=60000)
    pi_controller.disconnect()
    port = pi_controller.port
    qtbot.waitUntil(lambda: f"pi-gcs at {port}" in measure.status.text(), timeout=30000)
    text = measure.status.text()
    assert "\n" not in text and "Traceback" not in text
    assert len(re.findall(r"[.!?](?:\s|$)", text)) <= 1  # one sentence
    assert "Traceback" not in window.log_pane.toPlainText()
    assert wizard.currentId() == 1 and measure.result is None
    folder = measure.folder
    frames = yaml.safe_load((folder / "imageset.yaml").read_text())["frames"]
    assert 4 <= len(frames) < 21
    assert all((folder / f["image"]).stat().st_size > 1000 for f in frames)
    assert [f["pan_deg"] for f in frames] == pytest.approx(
        plan.angles()[:len(frames)], abs=1e-3)
    assert f"{len(frames)} of 21 frames" in measure.kept.text()
    # connected again: the same sweep keeps those frames and takes only the rest
    from core.acquisition.hardware import hardware_from_document
    from devices.emulators.pi_gcs import PiGcsEmulator
    from devices.emulators.pty_server import PtyServer

    kept = {f["image"]: (folder / f["image"]).stat().st_mtime_ns for f in frames}
    with PtyServer(PiGcsEmulator()) as server:
        config = hardware_from_document({**window.devices.config.to_document(),
                                         "turntable": {"driver": "pi-gcs", "port": server.port,
                                                       "axes": {"pan": "1", "tilt": "2"}}})
        wizard.reject()  # the wizard lets the rig go; then the controller is reconnected
        with qtbot.waitSignal(window.connection_tried, timeout=20000) as connected:
            window.connect_hardware(config)
        assert connected.args == [True]
        with qtbot.waitSignal(window.homed, timeout=30000):
            window.home_turntable()
        wizard = window.open_offset()
        wizard.page(0).step.setValue(1)
        wizard.next()
        qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=120000)
        window.pool.waitForDone(10000)
        assert wizard.page(1).folder == folder  # the sweep stopped part way, completed
    frames = yaml.safe_load((folder / "imageset.yaml").read_text())["frames"]
    assert len(frames) == 21
    assert {image: (folder / image).stat().st_mtime_ns for image in kept} == kept
    offset = yaml.safe_load((window.project / "calibration.yaml").read_text())["offset"]
    assert abs(offset["distance_mm"] - 82.02) < 0.5


def test_jogging_pan_and_tilt_on_a_pi_controller(window, qtbot, pi_controller):
    """Jog buttons move the controller's own axes ("1" pan, "2" tilt) by the step chosen,
    off the UI thread, and the view follows."""
    wizard = window.open_localize()
    capture = wizard.page(0)
    assert not capture.simulated_target.isHidden()  # the twin's camera: it can be placed
    turntable = window.devices.turntable
    pan0, tilt0 = turntable.position("1"), turntable.position("2")
    capture.jog_step.setCurrentIndex(capture.jog_step.findData(1.0))
    qtbot.mouseClick(capture.jog_buttons[("pan", 1)], QtCore.Qt.LeftButton)
    assert not capture.jog_buttons[("pan", -1)].isEnabled()  # one move at a time
    qtbot.waitUntil(lambda: "At pan" in capture.status.text(), timeout=30000)
    assert turntable.position("1") - pan0 == pytest.approx(1.0, abs=1e-4)
    assert turntable.position("2") == pytest.approx(tilt0, abs=1e-4)
    assert capture.pan.value() == pytest.approx(pan0 + 1.0, abs=0.01)
    first = capture.view.pixmap().cacheKey()
    capture.jog_step.setCurrentIndex(capture.jog_step.findData(10.0))
    qtbot.mouseClick(capture.jog_buttons[("tilt", -1)], QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: "tilt -10.00" in capture.status.text(), timeout=30000)
    assert turntable.position("2") - tilt0 == pytest.approx(-10.0, abs=1e-4)
    assert turntable.position("1") - pan0 == pytest.approx(1.0, abs=1e-4)
    assert capture.view.pixmap().cacheKey() != first  # the view refreshed
    assert capture.jog_buttons[("pan", 1)].isEnabled()


def test_localization_on_a_real_camera_offers_no_simulated_target(window, qtbot, tmp_path):
    """A main camera that is not the twin's (an OpenCV image sequence here): the
    placement of the simulated target is hidden, the target is described instead, and
    jogging still turns and looks."""
    import cv2
    import numpy as np

    from core.acquisition.hardware import hardware_from_document

    frames = tmp_path / "frames"
    frames.mkdir()
    for k in range(5):
        cv2.imwrite(str(frames / f"f{k:02d}.png"), np.full((240, 320), 40 * k, np.uint8))
    config = hardware_from_document({
        "rotvis_hardware": 1, "turntable": {"driver": "sim", "axes": {"pan": "pan"}},
        "cameras": {"main": {"backend": "opencv", "source": str(frames / "f%02d.png")}}})
    with qtbot.waitSignal(window.connection_tried, timeout=20000):
        window.connect_hardware(config)
    wizard = window.open_localize()
    capture = wizard.page(0)
    assert capture.simulated_target.isHidden() and not capture.board.isHidden()
    assert not capture.jog_buttons[("tilt", 1)].isEnabled()  # a one-axis turntable
    qtbot.mouseClick(capture.jog_buttons[("pan", -1)], QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: "At pan" in capture.status.text(), timeout=30000)
    assert "not in view" in capture.status.text()
    assert window.devices.turntable.position("pan") == pytest.approx(-1.0, abs=1e-6)
