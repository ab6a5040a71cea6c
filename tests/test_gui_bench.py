"""The operator at the bench, driven offscreen: Stop on a page that moves the rig and Stop
all axes in the main window halt the emulated controller on its pseudo-terminal at once
and keep the frames taken; closing a working wizard asks first; Back from a result does
not compute it again; the chain and the guide say what to do next; hardware that does not
answer at start says so and offers Retry."""

from __future__ import annotations

import time

import numpy as np
import pytest
import yaml

from app.gui.qt import QtCore, QtGui, QtWidgets
from tests.conftest import intrinsics_wizard_on

HALTED_WITHIN_S = 0.1


def _axis_position(server) -> float:
    emulator = server.emulator
    return emulator.axes["1"].position(emulator.clock())


def _frames(folder) -> int:
    manifest = folder / "imageset.yaml"
    return len(yaml.safe_load(manifest.read_text())["frames"]) if manifest.exists() else 0


def _halted_within(server, press) -> float:
    """Press (a callable) while the emulated pan axis moves; seconds from the press
    until the axis stood still for good (sampled every 5 ms for a second)."""
    pressed = time.monotonic()
    press()
    last, still_since = _axis_position(server), None
    while time.monotonic() - pressed < 1.0:
        QtWidgets.QApplication.processEvents()
        time.sleep(0.005)
        now = _axis_position(server)
        if now != last:
            still_since = None
        elif still_since is None:
            still_since = time.monotonic()
        last = now
    return (still_since or float("inf")) - pressed


def _start_the_sweep(window, qtbot, server):
    """The offset wizard's sweep under way on the slowed emulated pan axis, a few frames
    taken and a move in progress; (wizard, measure page)."""
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.accuracy.setValue(0.1)
    with qtbot.waitSignal(plan.planned, timeout=60000):
        plan.plan()
    server.emulator.axes["1"].velocity = 3.0  # deg/s: every step is a move of a second
    wizard.next()
    measure = wizard.page(1)
    qtbot.waitUntil(lambda: measure.folder is not None and _frames(measure.folder) >= 2,
                    timeout=120000)
    before = _axis_position(server)
    qtbot.waitUntil(lambda: _axis_position(server) != before, timeout=20000)  # moving
    return wizard, measure


def test_stop_on_the_sweep_page_halts_the_controller_and_keeps_the_frames(
        window, qtbot, pi_controller, twin_intrinsics):
    twin_intrinsics()
    wizard, measure = _start_the_sweep(window, qtbot, pi_controller)
    assert measure.cancel_button.text() == "Stop"
    assert not measure.views.pictures["main"].pixmap().isNull()  # what the camera took
    halted_s = _halted_within(pi_controller, measure.cancel_button.click)
    print(f"halted {1000 * halted_s:.0f} ms after Stop")
    assert halted_s < HALTED_WITHIN_S
    qtbot.waitUntil(lambda: "Stopped" in measure.status.text(), timeout=10000)
    taken = _frames(measure.folder)
    assert taken >= 2 and f"{taken} of {measure.planned} frames" in measure.kept.text()
    here = _axis_position(pi_controller)
    time.sleep(0.3)
    assert _axis_position(pi_controller) == here  # nothing moves it on
    assert not measure.cancel_button.isEnabled() and not measure.isComplete()
    assert window.devices.motion_stopped and window.allow_button.isVisible()
    assert "stopped by the operator" in window.log_pane.toPlainText()
    window.allow_button.click()
    assert not window.devices.motion_stopped and not window.allow_button.isVisible()
    wizard.reject()


def test_stop_all_axes_in_the_main_window_halts_what_a_wizard_moves(
        window, qtbot, pi_controller, twin_intrinsics):
    twin_intrinsics()
    wizard, measure = _start_the_sweep(window, qtbot, pi_controller)
    assert window.stop_action.shortcut().toString() == "Ctrl+."
    assert window.stop_action.shortcutContext() == QtCore.Qt.ApplicationShortcut
    halted_s = _halted_within(pi_controller, window.stop_action.trigger)
    assert halted_s < HALTED_WITHIN_S
    qtbot.waitUntil(lambda: "Stopped" in measure.status.text(), timeout=10000)
    assert _frames(measure.folder) >= 2
    wizard.reject()


def test_closing_a_working_wizard_asks_first(window, qtbot, monkeypatch):
    from app.gui.wizards.base import RigWizard

    answers = []
    monkeypatch.setattr(RigWizard, "confirm_close", lambda self: answers.pop(0))
    wizard = window.open_offset()
    plan = wizard.page(0)
    with qtbot.waitSignal(plan.planned, timeout=60000):
        plan.plan()
    wizard.next()  # the simulated sweep: a job of a minute
    measure = wizard.page(1)
    qtbot.waitUntil(lambda: measure.worker is not None and measure.worker.active)
    answers.append(False)
    qtbot.keyClick(wizard, QtCore.Qt.Key_Escape)
    assert wizard.isVisible() and measure.worker.active and not answers  # asked: kept on
    answers.append(True)
    qtbot.keyClick(wizard, QtCore.Qt.Key_Escape)
    assert not wizard.isVisible() and not answers
    qtbot.waitUntil(lambda: not measure.worker.active, timeout=10000)  # cancelled
    assert window.open_wizards == set()


def test_closing_an_idle_wizard_does_not_ask(window, monkeypatch):
    from app.gui.wizards.base import RigWizard

    monkeypatch.setattr(RigWizard, "confirm_close",
                        lambda self: (_ for _ in ()).throw(AssertionError("asked")))
    wizard = window.open_localize()
    wizard.reject()
    assert not wizard.isVisible()


def test_back_from_a_result_does_not_compute_it_again(window, qtbot, small_intrinsics):
    wizard = intrinsics_wizard_on(window, small_intrinsics)
    qtbot.waitUntil(lambda: wizard.currentId() == 3, timeout=120000)
    written = (window.project / "calibration.yaml").stat().st_mtime_ns
    back = wizard.button(QtWidgets.QWizard.BackButton)
    assert not back.isEnabled()  # the calibration is committed: no way back to it
    qtbot.mouseClick(back, QtCore.Qt.LeftButton)
    assert wizard.currentId() == 3
    assert (window.project / "calibration.yaml").stat().st_mtime_ns == written


def test_the_chain_says_what_to_do_next_and_opens_it(window, twin_intrinsics):
    chain = window.chain
    rows = [chain.table.item(row, 0).text() for row in range(chain.table.rowCount())]
    assert rows[0] == "Intrinsics of main" and rows[-1] == "Positions"
    assert chain.next_label.text() == "Next: Intrinsics of main."
    twin_intrinsics(names=("main", "aux1", "aux2", "aux3", "aux4"))
    window.show_results()
    states = {chain.table.item(row, 0).text(): chain.table.item(row, 1).text()
              for row in range(chain.table.rowCount())}
    assert states["Intrinsics of main"] == "done" and states["Pan and tilt axes"] == "not done"
    assert chain.next_label.text() == "Next: Auxiliary cameras' rig."
    wizard = chain.next_button
    assert wizard.text() == "Open Auxiliary cameras and axes…"
    opened = chain.open(chain.next)
    assert opened.windowTitle() == "Auxiliary cameras and axes"
    opened.reject()


def test_the_guide_and_the_raw_file(window, twin_intrinsics):
    guide = window.show_guide()
    text = guide.text.toPlainText()
    assert "Camera intrinsics" in text and "Ctrl+." in text and "stale" in text
    guide.reject()
    assert not window.raw_button.isEnabled()
    twin_intrinsics()
    window.show_results()
    assert window.raw_button.isEnabled() and window.report_action.isEnabled()
    raw = window.show_raw_file()
    assert "rotvis_calibration" in raw.findChild(QtWidgets.QPlainTextEdit).toPlainText()
    raw.reject()


def test_report_and_export_menu_entries_follow_the_buttons(window, twin_intrinsics):
    assert not window.report_button.isEnabled() and not window.report_action.isEnabled()
    assert not window.export_action.isEnabled()
    twin_intrinsics()
    window.show_results()
    assert window.report_action.isEnabled() and window.export_action.isEnabled()


def test_a_failure_said_before_goes_once_results_are_written(window, twin_intrinsics):
    (window.project / "calibration.yaml").write_text("rotvis_calibration: [")
    assert window.write_report(open_it=False) is None
    assert "Report not written" in window.statusBar().currentMessage()
    twin_intrinsics()
    window.show_results()
    assert window.statusBar().currentMessage() == ""


def test_hardware_that_does_not_answer_at_start_says_so_and_offers_retry(qtbot, tmp_path):
    from app.gui.main_window import MainWindow
    from devices.emulators.pi_gcs import PiGcsEmulator
    from devices.emulators.pty_server import PtyServer

    with PtyServer(PiGcsEmulator(mute=True)) as server:  # switched on, not answering
        settings = QtCore.QSettings(str(tmp_path / "settings.ini"),
                                    QtCore.QSettings.IniFormat)
        settings.setValue("project", str(tmp_path / "project"))
        settings.setValue("hardware", yaml.safe_dump({
            "rotvis_hardware": 1,
            "turntable": {"driver": "pi-gcs", "port": server.port,
                          "axes": {"pan": "1", "tilt": "2"}},
            "cameras": {"main": {"backend": "twin"}}}))
        window = MainWindow(settings=settings)
        qtbot.addWidget(window)
        text = window.rig_label.text().replace("\u200b", "")  # the breaks a path may take
        assert text.startswith(f"The configured hardware did not answer: pi-gcs at {server.port}")
        assert "no hardware configured" not in text and window.devices.simulated
        assert not window.retry_button.isHidden()
        server.emulator.mute = False  # the operator fixed it
        with qtbot.waitSignal(window.connection_tried, timeout=20000) as tried:
            window.retry_button.click()
        assert tried.args == [True] and not window.devices.simulated
        assert window.retry_button.isHidden() and "Connected" in window.rig_label.text()
        window.close()


def test_the_main_window_speaks_the_language_chosen_at_once(window):
    from app.gui import i18n

    try:
        window.choose_language("zh_CN")
        assert window.hardware_button.text() != "Hardware…"
        assert window.chain.title() != "Calibration, step by step"
        assert window.stop_action.text() != "Stop all axes"
        assert "log" not in window.log_pane.parent().title().lower()
    finally:
        window.choose_language("en")
        i18n.remove_translators()
    assert window.stop_action.text() == "Stop all axes"
    assert "started on the simulated rig" in window.log_pane.toPlainText()  # kept
    stops = [a for a in window.findChildren(QtGui.QAction)
             if a.shortcut().toString() == "Ctrl+."]
    assert stops == [window.stop_action]  # one Ctrl+., or Qt would take none


def test_the_plan_keeps_the_board_in_view_where_the_camera_sees_it(window, qtbot,
                                                                   twin_intrinsics):
    """Planned from an image taken now (the twin's board stands off-centre), the sweep
    loses none of its frames to the board leaving the view."""
    twin_intrinsics()
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.accuracy.setValue(0.05)
    with qtbot.waitSignal(plan.planned, timeout=60000):
        plan.plan()
    assert "as the camera sees it now" in plan.suggestion.text()
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=300000)
    result = wizard.page(2)
    assert "left out" not in result.warnings.text()
    kept = wizard.page(1).result.steps["offset"].used
    assert len(kept) == len(plan.angles())
    wizard.reject()


def test_the_plan_is_the_sweeps_geometry_or_refused_in_one_sentence(window, qtbot,
                                                                   twin_intrinsics):
    """The plan is made from the board as the camera sees it now, the sweep about the pan
    reading there at tilt 0, or refused in one sentence (the tilt turned away, the board
    out of view); the sweep then gives the sigma the plan said, and the twin's offset
    within 3 of it. (It planned for a face-on board where the camera saw none, and
    promised 0.033 mm for a sweep that gave 80.4 ± 1.4 mm, true 82.02.)"""
    import re

    twin_intrinsics()
    path = window.project / "calibration.yaml"
    written = yaml.safe_load(path.read_text())
    written["cameras"]["main"]["rms_px"] = 0.03  # as the intrinsics wizard finds the twin's
    path.write_text(yaml.safe_dump(written))
    table = window.devices.turntable
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.accuracy.setValue(0.1)

    def planned() -> str:
        with qtbot.waitSignal(plan.planned, timeout=60000):
            plan.plan()
        return plan.suggestion.text()

    table.move_to("tilt", 40.0)  # where the axes wizard's tilt sweep leaves it
    text = planned()
    assert text == ("The sweep turns pan at tilt 0 and the tilt reads 40.00°: turn it to 0 "
                    "(Rig, Home the turntable), then plan again.")
    assert (plan.start.value(), plan.stop.value()) == (-10.0, 10.0)  # nothing planned
    table.move_to("tilt", 0.0)
    table.move_to("pan", 25.0)  # the wall board out of view
    text = planned()
    assert text == ("The main camera does not see the whole board at pan 25.00°: turn the "
                    "turntable or move the board until it does, then plan again.")
    assert (plan.start.value(), plan.stop.value()) == (-10.0, 10.0)
    table.move_to("pan", 4.0)
    text = planned()
    assert "as the camera sees it now" in text and "face-on" not in text
    assert plan.start.value() + plan.stop.value() == pytest.approx(8.0)  # about pan 4
    assert " about pan 4.00° in " in text  # the sentence says so, as the boxes do
    expected_mm = float(re.search(r"([0-9.]+) mm expected", text).group(1))
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=300000)
    assert len(wizard.page(1).result.steps["offset"].used) == len(plan.angles())
    offset = yaml.safe_load(path.read_text())["offset"]
    print(f"planned {plan.angles()[0]:g} to {plan.angles()[-1]:g} deg: {expected_mm} mm; "
          f"measured {offset['distance_mm']:.3f} ± {offset['distance_std_mm']:.3f} mm")
    assert 0.5 < offset["distance_std_mm"] / expected_mm < 2.0
    true_mm = window.devices.rig.turntable.pan.distance_to(np.zeros(3))
    assert abs(offset["distance_mm"] - true_mm) < 3 * offset["distance_std_mm"]
    wizard.reject()


def test_progress_says_the_step_of_the_whole_and_speaks_the_language(qapp):
    from app.gui import i18n
    from app.gui.wizards.job_page import progress_text
    from core.pipeline.batch import step_stage

    stage = step_stage(2, 4, "detecting the rig's boards")
    assert progress_text(stage, 12, 61) == "step 2 of 4 · detecting the rig's boards: 12 of 61"
    assert progress_text("acquiring", 3, 21) == "acquiring: 3 of 21"
    try:
        i18n.install_translators("zh_CN")
        assert progress_text(stage, 12, 61) == "第 2 步，共 4 步 · 检测相机组的标定板：12 / 61"
        assert progress_text(step_stage(1, 3, "calibrating aux2"), 0, 1).startswith(
            "第 1 步，共 3 步 · 标定 aux2")
    finally:
        i18n.remove_translators()


def test_the_results_read_in_the_language_chosen(window, twin_intrinsics):
    from app.gui import i18n

    twin_intrinsics()
    window.show_results()
    assert "image size" in window.results.toPlainText()
    try:
        window.choose_language("zh_CN")
        shown = window.results.toPlainText()
        assert "相机 main" in shown and "图像尺寸" in shown and "image size" not in shown
    finally:
        window.choose_language("en")
        i18n.remove_translators()


def test_a_job_page_reads_next_not_commit(window):
    wizard = window.open_localize()
    assert (wizard.buttonText(QtWidgets.QWizard.CommitButton)
            == wizard.buttonText(QtWidgets.QWizard.NextButton))
    wizard.reject()


def test_a_cores_error_reaches_the_window_in_its_language(qtbot):
    """A job's failure is shown through app.gui.worker in the installed language, its
    parameters put back, in the application's words (its wizard, not --calib)."""
    from app.gui import i18n
    from app.gui.worker import JobWorker
    from core.errors import InputError
    from core.messages import say

    def job():
        raise InputError(say("no intrinsics for camera {camera}: give intrinsics frames or an "
                             "earlier calibration (--calib)", camera="aux3"))
        yield

    pool = QtCore.QThreadPool()
    try:
        i18n.install_translators("zh_CN")
        worker = JobWorker(job)
        with qtbot.waitSignal(worker.signals.failed, timeout=10000) as failed:
            pool.start(worker)
        assert failed.args == ["没有相机 aux3 的内参：请先用向导“相机内参”标定"]
    finally:
        pool.waitForDone(5000)
        i18n.remove_translators()


def test_garbage_is_collected_in_the_gui_thread_only(qapp):
    """While the application runs, Python's collector is off and a timer of the UI
    thread collects instead: a Qt object in a reference cycle is never destroyed from a
    job's thread."""
    import gc

    from app.gui.launch import collected_in_the_gui_thread

    try:
        collector = collected_in_the_gui_thread()
        assert not gc.isenabled() and collector.timer.isActive()
        assert collector.timer.thread() is QtCore.QThread.currentThread()
    finally:
        collector.timer.stop()
        gc.enable()
