"""The desktop application keeps the calibration true, tried as an operator would on the
simulated rig: a move of the main camera makes the axes stale and localization refuses
them until they are taken again; results of simulated images say so; no raw image set
is deleted or written over; a calibration.yaml that is not rotvis's never crashes a
wizard and is left as it was; the same figure reads the same in every front end."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from app.gui.qt import QtCore
from core.calibration.document import load_calibration
from core.reporting.chain import SIMULATED
from tests.conftest import intrinsics_wizard_on
from tests.test_axes_wizard import CAMERAS, procedure_on_the_turntable


def _capture(qtbot, wizard, name: str, azimuth: float) -> np.ndarray:
    """Place the twin's dots at `azimuth`, aim, capture one frame of position `name`;
    the dots' true centre in the world (the main camera at zero, before any move)."""
    capture = wizard.page(0)
    capture.azimuth.setValue(azimuth)
    capture.place_target()
    rig = capture.rig
    centre = rig.targets["dots"].pose_in_world.apply(
        rig.targets["dots"].target.object_points().mean(axis=0))
    frames = capture.frames
    capture.turn()
    qtbot.waitUntil(lambda: "in view" in capture.status.text(), timeout=30000)
    capture.position.setText(name)
    qtbot.mouseClick(capture.capture_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: capture.frames == frames + 1, timeout=30000)
    return centre


def _sweep(qtbot, wizard):
    """The offset wizard's sweep (-10..10 deg in 2 deg steps) taken and fitted."""
    plan = wizard.page(0)
    plan.start.setValue(-10)
    plan.stop.setValue(10)
    plan.step.setValue(2)
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=120000)
    return wizard.page(2)


@pytest.mark.small_rig
def test_alignment_then_localization_refuses_stale_axes_until_taken_again(
        window, qtbot, twin_intrinsics):
    table = window.devices.rig.turntable
    twin_intrinsics(CAMERAS, turntable={"frame": "main", "pan": table.pan.to_spec(),
                                        "tilt": table.tilt.to_spec(),
                                        "reading_noise_deg": 0.003})
    project = window.project
    offset = window.open_offset()
    result = _sweep(qtbot, offset)
    measured = load_calibration(project / "calibration.yaml").offset
    assert measured.provenance.simulated and measured.provenance.by == "the offset wizard"
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: result.aligned is not None, timeout=180000)
    assert "marked stale" in result.alignment.item(result.alignment.count() - 1).text()
    offset.accept()
    stale = load_calibration(project / "calibration.yaml")
    assert stale.turntable.is_stale
    # the offset of the camera's new place, from the loop's last sweep, checked by it
    assert not stale.offset.is_stale and stale.offset.verification is not None
    assert "moved by the alignment" in stale.turntable.validity.stale_because
    assert "stale since" in window.results.toPlainText()  # the main window shows it

    # localization: refused as it opens, before a frame is taken, saying what is stale,
    # since when, and what to take again; Capture refuses too
    localize = window.open_localize()
    capture = localize.page(0)
    text = capture.refusal.text()
    assert text.startswith("The turntable's axes cannot be used: stale since ")
    assert "moved by the alignment" in text and "Auxiliary cameras and axes" in text
    capture.position.setText("P01")
    qtbot.mouseClick(capture.capture_button, QtCore.Qt.LeftButton)
    assert capture.status.text() == text and capture.frames == 0 and capture.folder is None
    assert not capture.isComplete()
    assert load_calibration(project / "calibration.yaml").localization is None
    localize.reject()

    # the axes taken again on the rig's turntable, with the camera where it now stands
    procedure_on_the_turntable(window, qtbot).accept()
    taken = load_calibration(project / "calibration.yaml")
    assert not taken.turntable.is_stale and not taken.registration.is_stale

    localize = window.open_localize()
    centre = _capture(qtbot, localize, "P01", 40.0)
    localize.next()
    qtbot.waitUntil(lambda: localize.currentId() == 2, timeout=60000)
    stage = window.devices.stage
    moved = np.array([stage.position("x"), 0.0, stage.position("z")])  # the camera's move
    located = localize.page(2).positions["P01"]
    error = np.linalg.norm(located.xyz_mm - (centre - moved))  # in main, where it now is
    # stale, it was 82 mm off; with the procedure's one register shot, 1 to 2 mm off
    # (beyond the sigma it reported); with the reference board at twelve places, 0.004 mm
    # off with a sigma of 0.14 mm
    assert error < 3 * located.radial_std_mm
    assert load_calibration(project / "calibration.yaml").localization.provenance.simulated


@pytest.mark.small_rig
def test_no_wizard_deletes_or_overwrites_a_raw_image_set(window, qtbot, twin_intrinsics):
    table = window.devices.rig.turntable
    twin_intrinsics(turntable={"frame": "main", "pan": table.pan.to_spec(),
                               "tilt": table.tilt.to_spec(), "reading_noise_deg": 0.003})
    localize = window.open_localize()
    _capture(qtbot, localize, "P01", 40.0)
    localize.next()
    qtbot.waitUntil(lambda: localize.currentId() == 2, timeout=60000)
    localize.accept()
    calibration = load_calibration(window.project / "calibration.yaml")
    first_set = calibration.localization.provenance.image_set.manifest
    before = {p: p.read_bytes() for p in first_set.parent.rglob("*") if p.is_file()}
    window.open_localize().reject()  # opened and cancelled: nothing touched
    offset = window.open_offset()
    _sweep(qtbot, offset)
    offset.back()
    offset.back()
    offset.next()  # measured again: a new set beside the first
    qtbot.waitUntil(lambda: offset.currentId() == 2, timeout=120000)
    offset.accept()
    sets = sorted(p.name for p in (window.project / "sets").iterdir())
    assert sets == ["localize-001", "offset-001", "offset-002"]
    assert {p: p.read_bytes() for p in first_set.parent.rglob("*") if p.is_file()} == before
    now = load_calibration(window.project / "calibration.yaml")
    for section in now.sections():  # no section names images that are gone
        if section.provenance.image_set is not None:
            assert section.provenance.image_set.manifest.is_file()
    assert now.offset.provenance.image_set.manifest.parent.name == "offset-002"
    assert (window.project / "sets" / "offset-001" / "imageset.yaml").is_file()


@pytest.mark.parametrize("foreign", [
    "rotvis_calibration: [\n",  # broken YAML
    "%YAML:1.0\n---\nimage_width: 1224\nimage_height: 1025\ncamera_matrix: !!opencv-matrix\n"
    "   rows: 3\n   cols: 3\n   dt: d\n   data: [1763., 0., 630., 0., 1764., 489., 0., 0., 1.]\n",
])
def test_a_foreign_calibration_yaml_never_crashes_and_is_left_as_it_was(window, qtbot,
                                                                        small_intrinsics,
                                                                        foreign):
    path = window.project / "calibration.yaml"
    path.write_text(foreign)
    window.show_results()
    assert "is not a rotvis calibration file" in window.results.toPlainText()
    before = path.read_bytes()
    wizard = intrinsics_wizard_on(window, small_intrinsics)  # a simulated set, saved
    qtbot.waitUntil(lambda: wizard.currentId() == 3, timeout=120000)
    results = wizard.page(3)
    beside = window.project / "calibration-1.yaml"
    assert "calibration.yaml is not a rotvis calibration file" in results.written.text()
    assert str(beside) in results.written.text()
    assert path.read_bytes() == before
    kept = load_calibration(beside).cameras["main"]
    assert kept.provenance.simulated and kept.provenance.by == "the intrinsics wizard"
    wizard.accept()
    assert [s.state for s in window.chain.steps if s.camera == "main"] == [SIMULATED]
    axes = window.open_axes()  # it uses the intrinsics written beside
    axes.page(0).turntable.setChecked(True)
    missing = axes.page(0).note.text()
    assert "no intrinsics for aux1, aux2, aux3, aux4:" in missing and "main" not in missing
    assert path.read_bytes() == before


def _import_twin_intrinsics(window, names, folder):
    """Import the twin's intrinsics of `names` through the intrinsics wizard's import, as
    a rotvis file calibrated elsewhere (written in `folder`); the wizard's first page."""
    from tests.conftest import twin_camera_entries

    source = folder / f"elsewhere-{'-'.join(names)}.yaml"
    source.write_text(yaml.safe_dump({"rotvis_calibration": 1,
                                      "cameras": twin_camera_entries(window, names)}))
    page = window.open_intrinsics().page(0)
    page.import_file(str(source))
    return page


@pytest.mark.parametrize("foreign", [
    "rotvis_calibration: [\n",  # broken YAML
    "%YAML:1.0\n---\nimage_width: 1224\nimage_height: 1025\ncamera_matrix: !!opencv-matrix\n"
    "   rows: 3\n   cols: 3\n   dt: d\n   data: [1763., 0., 630., 0., 1764., 489., 0., 0., 1.]\n",
])
def test_beside_a_foreign_calibration_yaml_the_application_works_on_with_the_file_it_wrote(
        window, qtbot, tmp_path, foreign):
    from core.reporting.chain import DONE

    path = window.project / "calibration.yaml"
    path.write_text(foreign)
    before = path.read_bytes()
    window.show_results()
    beside = window.project / "calibration-1.yaml"
    note = "calibration.yaml is not a rotvis calibration file"

    page = _import_twin_intrinsics(window, ["main"], tmp_path)
    assert str(beside) in page.status.text() and note in page.status.text()
    states = {step.camera: step.state for step in window.chain.steps
              if step.key == "intrinsics"}
    assert states["main"] == DONE and window.chain.table.item(0, 1).text() == "done"
    assert window.export_button.isEnabled() and window.report_button.isEnabled()
    assert "calibration-1.yaml" in window.results.toPlainText()
    assert "does not read" not in window.results.toPlainText()
    log = window.log_pane.toPlainText()
    assert log.count(note) == 1 and log.count(str(beside)) == 1  # said once

    page = _import_twin_intrinsics(window, ["aux1"], tmp_path)  # a second step: same file
    assert not (window.project / "calibration-2.yaml").exists()
    assert set(load_calibration(beside).cameras) == {"main", "aux1"}
    states = {step.camera: step.state for step in window.chain.steps
              if step.key == "intrinsics"}
    assert states["main"] == states["aux1"] == DONE
    assert window.log_pane.toPlainText().count(note) == 1  # not said again
    assert page.status.text() == f"Written to {beside}"
    assert window.open_export().calibration_file == beside
    plan = window.open_offset().page(0)  # the planner plans from the file in use
    plan.plan()
    assert plan.suggestion.text() == "Planning…"
    qtbot.waitUntil(plan.plan_button.isEnabled, timeout=120000)
    assert path.read_bytes() == before  # the foreign file untouched, byte for byte


@pytest.mark.small_rig
def test_a_figure_reads_the_same_in_the_wizard_the_window_and_the_report(
        window, qtbot, twin_intrinsics, tmp_path):
    """The offset's distance: the wizard's sentence, the main window's results (the
    command line's text) and the HTML report show one text for it."""
    from app.cli.main import main
    from core.pipeline.offset import summarize

    twin_intrinsics()
    offset = window.open_offset()
    result = _sweep(qtbot, offset)
    calibration = load_calibration(window.project / "calibration.yaml")
    [summary] = summarize(calibration, None)
    distance = summary.figure("offset.distance").text
    assert distance.endswith(" mm") and " ± " in distance
    assert distance in result.summary.text()
    assert f"distance of the optical centre from the pan axis: {distance}" in (
        window.results.toPlainText())
    report = tmp_path / "report.html"
    assert main(["report", str(window.project / "calibration.yaml"), "-o", str(report)]) == 0
    assert f"<td>{distance}</td>" in report.read_text()
    written = yaml.safe_load((window.project / "calibration.yaml").read_text())["offset"]
    assert written["provenance"]["simulated"] is True


# --- what would go stale is asked first -----------------------------------------------------

class Answering:
    """Answers the next question box (a QMessageBox the window or a wizard shows, modal)
    with `button`, keeping its text in `asked`; gives up after `patience_ms`."""

    def __init__(self, button, patience_ms: int = 5000):
        from app.gui.qt import QtWidgets

        self.button, self.asked, self.tries = button, [], patience_ms // 20
        self.timer = QtCore.QTimer()
        self.timer.setInterval(20)
        self.timer.timeout.connect(self._answer)
        self._widgets = QtWidgets
        self.timer.start()

    def _answer(self) -> None:
        box = self._widgets.QApplication.activeModalWidget()
        self.tries -= 1
        if isinstance(box, self._widgets.QMessageBox):
            self.asked.append(box.text())
            box.button(self.button).click()
            self.timer.stop()
        elif self.tries <= 0:
            self.timer.stop()


def _calibrated_project(window) -> None:
    """The project's calibration.yaml: every section, taken before (schema 1)."""
    from tests.test_calibration_model import SCHEMA_1

    (window.project / "calibration.yaml").write_text(yaml.safe_dump(SCHEMA_1))


DEPENDING_ON_MAIN = ("the main camera's registration", "the turntable's axes",
                     "the optical centre's offset from the pan axis",
                     "the localized positions")


def test_importing_intrinsics_over_calibrated_ones_asks_first_naming_what_goes_stale(
        window, qtbot, tmp_path):
    from app.gui.qt import QtWidgets

    _calibrated_project(window)
    path = window.project / "calibration.yaml"
    before = path.read_bytes()
    model = window.devices.rig.cameras["main"].model
    source = tmp_path / "elsewhere.yaml"
    source.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {"main": {
        "image_size": list(model.image_size), "camera_matrix": model.camera_matrix.tolist(),
        "dist_coeffs": model.dist_coeffs.tolist()}}}))
    page = window.open_intrinsics().page(0)

    no = Answering(QtWidgets.QMessageBox.No)
    page.import_file(str(source))
    assert len(no.asked) == 1 and all(name in no.asked[0] for name in DEPENDING_ON_MAIN)
    assert path.read_bytes() == before  # byte for byte
    assert page.status.text().startswith("Not imported: ")

    yes = Answering(QtWidgets.QMessageBox.Yes)
    page.import_file(str(source))
    assert yes.asked == no.asked
    written = load_calibration(path)
    assert {s.address for s in written.sections() if s.is_stale} == {
        "registration", "turntable", "offset", "localization"}

    again = Answering(QtWidgets.QMessageBox.Yes, patience_ms=500)  # the same intrinsics
    page.import_file(str(source))  # again: nothing more goes stale, nothing is asked
    qtbot.wait(600)
    assert again.asked == [] and "calibration.yaml" in page.status.text()


def test_the_main_camera_was_moved_asks_first_naming_what_goes_stale(window, qtbot,
                                                                      twin_intrinsics):
    from app.gui.qt import QtWidgets

    _calibrated_project(window)
    path = window.project / "calibration.yaml"
    before = path.read_bytes()

    no = Answering(QtWidgets.QMessageBox.No)
    window.camera_moved()
    assert len(no.asked) == 1 and all(name in no.asked[0] for name in DEPENDING_ON_MAIN)
    assert path.read_bytes() == before  # byte for byte

    yes = Answering(QtWidgets.QMessageBox.Yes)
    window.camera_moved()
    assert yes.asked == no.asked
    assert {s.address for s in load_calibration(path).sections() if s.is_stale} == {
        "registration", "turntable", "offset", "localization"}

    twin_intrinsics(names=("main",))  # nothing depends on where main stands: no question
    unasked = Answering(QtWidgets.QMessageBox.Yes, patience_ms=300)
    window.camera_moved()
    qtbot.wait(400)
    assert unasked.asked == []
    assert not any(s.is_stale for s in load_calibration(path).sections())


def test_the_chains_next_intrinsics_open_on_the_camera_of_the_step(window, qtbot,
                                                                   twin_intrinsics):
    twin_intrinsics(names=("main",))  # the rig's cameras: main and aux1 to aux4
    window.show_results()
    chain = window.chain
    assert (chain.next.key, chain.next.camera) == ("intrinsics", "aux1")
    assert "aux1" in chain.next_label.text()
    qtbot.mouseClick(chain.next_button, QtCore.Qt.LeftButton)
    wizard = next(iter(window.open_wizards))
    assert wizard.page(0).camera.currentText() == "aux1"
    row = next(k for k, step in enumerate(chain.steps) if step.camera == "aux2")
    chain.table.cellDoubleClicked.emit(row, 0)  # a step of the table: its camera too
    assert {w.page(0).camera.currentText() for w in window.open_wizards} == {"aux1", "aux2"}


def _measured(window, qtbot, twin_intrinsics):
    """The offset wizard on its result page, the sweep taken and fitted."""
    twin_intrinsics()
    offset = window.open_offset()
    return offset, _sweep(qtbot, offset)


def _first_sweeps_last_frame(frames: int) -> int:
    """The alignment's bar as the first sweep's last frame is taken: the bar is the whole
    loop's (core.jobs.Progress.fraction), ALIGNMENT_MOVES + 1 sweeps of `frames`."""
    from app.gui.wizards.job_page import BAR_STEPS
    from app.gui.wizards.offset import ALIGNMENT_MOVES

    return round((frames - 1) / ((ALIGNMENT_MOVES + 1) * frames) * BAR_STEPS)


def _chain_row(window, key: str) -> str:
    [row] = [i for i, s in enumerate(window.chain.steps) if s.key == key]
    return window.chain.table.item(row, 1).text()


def test_a_converged_alignment_shows_done_in_the_chain(window, qtbot, twin_intrinsics):
    offset, result = _measured(window, qtbot, twin_intrinsics)
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: result.aligned is not None, timeout=180000)
    assert result.aligned.converged
    offset.accept()
    written = load_calibration(window.project / "calibration.yaml")
    assert written.offset.verification is not None and not written.offset.is_stale
    assert _chain_row(window, "alignment") == "done (simulated)"


@pytest.mark.small_rig
def test_a_stop_before_any_move_marks_nothing_moved(window, qtbot, twin_intrinsics):
    offset, result = _measured(window, qtbot, twin_intrinsics)
    stage = window.devices.stage
    before = [stage.position(a) for a in ("x", "z")]
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    from app.gui.wizards.offset import ALIGNMENT_SWEEP_DEG

    # the first sweep's last frame: the stop comes as it is taken or fitted, before a move
    last = _first_sweeps_last_frame(len(ALIGNMENT_SWEEP_DEG))
    qtbot.waitUntil(lambda: result.progress.value() >= last, timeout=30000)
    qtbot.wait(100)
    qtbot.mouseClick(result.stop_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: result.stop_button.isEnabled() is False
                    and result.align_button.isEnabled(), timeout=30000)
    assert [stage.position(a) for a in ("x", "z")] == before
    written = load_calibration(window.project / "calibration.yaml")
    assert not written.offset.is_stale
    texts = [result.alignment.item(i).text() for i in range(result.alignment.count())]
    assert not any("marked stale" in t for t in texts)
    # a later alignment that succeeds replaces what the chain says
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: result.aligned is not None, timeout=180000)
    offset.accept()
    assert "stopped part way" not in window.chain.next_label.text()


@pytest.mark.small_rig
def test_stop_in_the_alignment_says_so_at_once_and_ends_quickly(window, qtbot,
                                                                twin_intrinsics):
    import time

    offset, result = _measured(window, qtbot, twin_intrinsics)
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    from app.gui.wizards.offset import ALIGNMENT_SWEEP_DEG

    # the first sweep's last frame: the fit of the sweep follows
    last = _first_sweeps_last_frame(len(ALIGNMENT_SWEEP_DEG))
    qtbot.waitUntil(lambda: result.progress.value() >= last, timeout=30000)
    qtbot.wait(50)
    qtbot.mouseClick(result.stop_button, QtCore.Qt.LeftButton)
    texts = [result.alignment.item(i).text() for i in range(result.alignment.count())]
    assert "Stopping…" in texts
    started = time.monotonic()
    qtbot.waitUntil(lambda: result.align_button.isEnabled(), timeout=30000)
    assert time.monotonic() - started < 1.0  # the issue asks for a second (0.35 s seen)
    offset.reject()


@pytest.mark.small_rig
def test_finish_and_back_are_disabled_while_the_alignment_runs(window, qtbot,
                                                               twin_intrinsics):
    from app.gui.qt import QtWidgets

    offset, result = _measured(window, qtbot, twin_intrinsics)
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    assert not offset.button(QtWidgets.QWizard.FinishButton).isEnabled()
    assert not offset.button(QtWidgets.QWizard.BackButton).isEnabled()
    qtbot.waitUntil(lambda: result.aligned is not None, timeout=180000)
    assert offset.button(QtWidgets.QWizard.FinishButton).isEnabled()


def test_an_alignment_whose_offset_is_gone_from_the_file_says_what_is_not_written(
        window, qtbot, twin_intrinsics, caplog):
    """calibration.yaml lost the offset while the alignment ran: the log says that the
    offset where the alignment left the camera could not be written, and why (not that
    the move was not recorded), and nothing is written in its place."""
    import logging

    import yaml

    offset, result = _measured(window, qtbot, twin_intrinsics)
    path = window.project / "calibration.yaml"
    written = yaml.safe_load(path.read_text())
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    del written["offset"]
    path.write_text(yaml.safe_dump(written))
    with caplog.at_level(logging.INFO, logger="rotvis"):
        qtbot.waitUntil(lambda: result.aligned is not None, timeout=180000)
    offset.accept()
    said = [r.getMessage() for r in caplog.records]
    assert ("alignment: the offset where it left the camera is not written: calibration.yaml "
            "no longer holds the main camera's intrinsics and offset") in said
    assert not any("the move is not recorded" in line for line in said)
    assert "offset" not in yaml.safe_load(path.read_text())
