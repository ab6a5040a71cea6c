"""The localization wizard's capture page (issue 34, defect 15): stale axes are said as
the page opens, before any frame is taken, and Capture refuses them as Locate would,
naming the wizard to run again; after a Stop of a turn the pan box shows where the axis
stopped (read back from it), not the goal it was turning to."""

from __future__ import annotations

import pytest

from app.gui.qt import QtCore, QtWidgets


def _page_text(page: QtWidgets.QWidget) -> str:
    return "\n".join(label.text() for label in page.findChildren(QtWidgets.QLabel))


def test_stale_axes_are_said_before_capturing_and_capture_refuses_them(window, qtbot,
                                                                        twin_intrinsics):
    from core.project import CalibrationFile, moved_by_hand

    table = window.devices.rig.turntable
    axes = {"frame": "main", "pan": table.pan.to_spec(), "tilt": table.tilt.to_spec(),
            "reading_noise_deg": 0.003}
    twin_intrinsics(turntable=axes)
    CalibrationFile(window.project / "calibration.yaml").record_camera_moved(
        "main", moved_by_hand("main"))
    wizard = window.open_localize()
    capture = wizard.page(0)
    said = _page_text(capture)  # as it opens: nothing captured, nothing turned yet
    assert "The turntable's axes cannot be used: stale since " in said
    assert "moved by hand" in said and "Auxiliary cameras and axes" in said
    capture.place_target()
    capture.turn()
    qtbot.waitUntil(lambda: "in view" in capture.status.text(), timeout=30000)
    qtbot.mouseClick(capture.capture_button, QtCore.Qt.LeftButton)
    qtbot.wait(500)
    assert capture.frames == 0 and capture.folder is None  # nothing taken, no set begun
    assert not list((window.project / "sets").glob("localize*"))
    assert "cannot be used" in capture.status.text() and not capture.isComplete()
    # the axes taken again (in another window, say): read again at Capture, which takes it
    twin_intrinsics(turntable=axes)
    qtbot.mouseClick(capture.capture_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: capture.frames == 1, timeout=30000)
    assert "cannot be used" not in _page_text(capture)


def test_after_a_stop_the_pan_box_shows_where_the_axis_stopped(window, qtbot):
    wizard = window.open_localize()
    capture = wizard.page(0)
    turntable = window.devices.turntable
    capture.pan.setValue(170.0)  # about a second's turn on the simulated turntable
    capture.turn()
    qtbot.waitUntil(lambda: 20.0 < turntable.position("pan") < 120.0, timeout=10000)
    qtbot.mouseClick(capture.stop_button, QtCore.Qt.LeftButton)
    qtbot.waitUntil(lambda: "Stopped" in capture.status.text(), timeout=10000)
    stopped = turntable.position("pan")
    assert 20.0 < stopped < 165.0  # it did stop short of the goal
    assert capture.pan.value() == pytest.approx(stopped, abs=0.01)
    assert capture.tilt.value() == pytest.approx(turntable.position("tilt"), abs=0.01)
