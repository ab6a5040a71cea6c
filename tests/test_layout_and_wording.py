"""Layout and wording of the windows (issue 34, defect 18), through the real window: the
two-line "Next:" label clear of the chain's last row, the results' lines whole, the
reference distances' table showing every row, the alignment's words not drawn over by
its bar, the axes page's Stop saying what the other pages say (and how many frames are
kept), and the alignment's Stop not promising frames that it does not keep."""

from __future__ import annotations

import numpy as np
import yaml

from app.gui.qt import QtCore, QtWidgets

IDENTITY = {"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [0, 0, 0]}


def _stale_registration(window) -> None:
    """calibration.yaml with the twin's intrinsics, a rig, a registration and axes, the
    main camera then moved by hand: the chain's next step is a long sentence (why the
    registration is stale), and so are the results' lines of the stale sections."""
    from core.project import CalibrationFile, moved_by_hand

    rig = window.devices.rig
    cameras = {}
    for name, camera in rig.cameras.items():
        model = camera.model
        cameras[name] = {"image_size": list(model.image_size),
                         "camera_matrix": model.camera_matrix.tolist(),
                         "dist_coeffs": model.dist_coeffs.tolist()}
    for name in ("aux2", "aux3", "aux4"):
        cameras[name]["pose_in_reference"] = IDENTITY
    table = rig.turntable
    (window.project / "calibration.yaml").write_text(yaml.safe_dump({
        "rotvis_calibration": 1, "cameras": cameras, "rig_reference": "aux1",
        "main_in_reference": IDENTITY,
        "turntable": {"frame": "main", "pan": table.pan.to_spec(),
                      "tilt": table.tilt.to_spec(), "reading_noise_deg": 0.003}}))
    CalibrationFile(window.project / "calibration.yaml").record_camera_moved(
        "main", moved_by_hand("main"))
    window.show_results()


def test_the_next_label_stays_clear_of_the_chains_last_row(window, qtbot):
    _stale_registration(window)
    window.resize(800, 600)  # a small screen: the splitter gives the chain its least
    chain = window.chain
    label, table = chain.next_label, chain.table

    def laid_out() -> None:
        assert label.text().startswith("Next: take main camera's registration again")
        lines = label.heightForWidth(label.width()) // label.fontMetrics().lineSpacing()
        assert lines >= 2  # the case of the issue: it wraps
        last = table.visualRect(table.model().index(table.rowCount() - 1, 0))
        last_row = QtCore.QRect(table.viewport().mapTo(chain, last.topLeft()), last.size())
        assert not label.geometry().intersects(last_row)
        assert label.height() >= label.heightForWidth(label.width())  # every line shown
        shown = table.viewport().height()
        assert shown >= sum(table.rowHeight(r) for r in range(table.rowCount()))

    # once Qt has laid the window out again (a fixed 100 ms was too short on a busy
    # machine: the label 2 px over the last row, mid-way)
    qtbot.waitUntil(laid_out, timeout=5000)


def test_the_results_lines_are_not_cut_off(window, qtbot):
    _stale_registration(window)
    window.resize(1100, 830)
    qtbot.wait(100)
    results = window.results
    widest = max(results.toPlainText().splitlines(), key=results.fontMetrics().horizontalAdvance)
    assert "stale since" in widest  # a line wider than the pane ...
    assert results.fontMetrics().horizontalAdvance(widest) > results.viewport().width()
    assert results.horizontalScrollBar().maximum() == 0  # ... shown whole, wrapped


def test_the_reference_table_shows_every_row(window, qtbot, tmp_path, twin_intrinsics):
    from tests.test_gui_calibration import _capture

    table = window.devices.rig.turntable
    twin_intrinsics(turntable={"frame": "main", "pan": table.pan.to_spec(),
                               "tilt": table.tilt.to_spec(), "reading_noise_deg": 0.001})
    wizard = window.open_localize()
    truth = {name: _capture(qtbot, wizard, name, azimuth)
             for name, azimuth in (("P01", 40.0), ("P02", -100.0), ("P03", 0.0))}
    wizard.next()
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=60000)
    positions = wizard.page(2)
    reference = tmp_path / "distances.csv"
    reference.write_text("from,to,distance_mm\n" + "".join(
        f"{a},{b},{np.linalg.norm(truth[a] - truth[b]):.3f}\n"
        for a, b in (("P01", "P02"), ("P01", "P03"), ("P02", "P03"))))
    positions.compare(str(reference))
    qtbot.wait(100)
    for shown in (positions.comparison, positions.table):
        assert shown.rowCount() == 3
        rows = sum(shown.rowHeight(r) for r in range(shown.rowCount()))
        assert shown.viewport().height() >= rows  # 2 of 3 rows were shown (71 of 90 px)
    # nothing under the view, however small the wizard (the 3D view, never smaller than
    # its minimum, covered the Compare button at the wizard's own size)
    wizard.resize(900, 420)
    qtbot.wait(100)
    view = positions.view.geometry()
    [button] = [b for b in positions.findChildren(QtWidgets.QPushButton)
                if b.text().startswith("Compare with reference distances")]
    for widget in (button, positions.table, positions.comparison):
        assert widget.parentWidget() is positions.view.parentWidget()
        assert not widget.geometry().intersects(view), widget
    assert view.height() >= positions.view.minimumHeight() > 0


def test_the_alignments_words_beside_its_bar_and_its_stop_promises_no_frames(
        window, qtbot, twin_intrinsics):
    from tests.test_gui_calibration import _sweep

    twin_intrinsics()
    offset = window.open_offset()
    result = _sweep(qtbot, offset)
    sets = sorted((window.project / "sets").iterdir())
    assert "frames taken are kept" not in result.stop_button.toolTip()  # it keeps none
    qtbot.mouseClick(result.align_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: result.progress.value() > 0, timeout=30000)
    words = result.stage
    assert words.text().startswith("measuring the offset: ")
    assert not result.progress.isTextVisible()  # no words on the bar for its chunk to cover
    assert not words.geometry().intersects(result.progress.geometry())
    assert words.width() >= words.sizeHint().width()  # not cut
    qtbot.mouseClick(result.stop_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: result.align_button.isEnabled(), timeout=30000)
    said = [result.alignment.item(i).text() for i in range(result.alignment.count())]
    assert said[-1].startswith("Stopped") and "kept" not in said[-1]
    assert sorted((window.project / "sets").iterdir()) == sets  # and none were


def test_a_stop_on_the_axes_page_says_stopped_and_how_many_frames_are_kept(
        window, qtbot, twin_intrinsics):
    from core.formats.imageset import load_imageset
    from tests.test_axes_wizard import CAMERAS, QUICK

    twin_intrinsics(CAMERAS)
    wizard = window.open_axes()
    wizard.page(0).turntable.setChecked(True)
    wizard.procedure = dict(QUICK)
    wizard.next()
    fit = wizard.page(1)
    qtbot.waitUntil(lambda: fit.status.text().startswith("acquiring: 3 of"), timeout=60000)
    qtbot.mouseClick(fit.cancel_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: fit.status.text() not in ("Stopping…", "")
                    and not fit.status.text().startswith("acquiring"), timeout=30000)
    assert fit.status.text() == ("Stopped: every axis was halted where it stood; the frames "
                                 "taken are kept.")  # not "Cancelled."
    taken = len(load_imageset(fit.folder / "imageset.yaml").frames)
    planned = 61  # the quick procedure's frames that the simulated cameras see (QUICK)
    assert 0 < taken < planned
    assert fit.kept.text().startswith(f"{taken} of {planned} frames taken are kept in "
                                      f"{fit.folder}")
