"""The operator's Stop: every axis of the rig halted now, from any window.

A controller's stop is a single character sent at once and then a few exchanges (a
feed hold's end, an error read back), which the window must not wait for: it runs in a
thread of its own, and the log says what was stopped. Once stopped, the rig refuses
moves until the operator allows motion again (`devices.rig_devices.RigDevices`).
"""

from __future__ import annotations

import logging
import threading

from app.gui.qt import QtCore, QtGui, QtWidgets

LOG = logging.getLogger("rotvis")
SHORTCUT = "Ctrl+."  # Stop all axes, in every window of the application


def stop_rig(rig) -> None:
    """Halt every axis of `rig` (`devices.rig_devices.RigDevices`) now, off the UI
    thread; a controller that could not be told is named in the log."""

    def halt() -> None:
        translate = QtCore.QCoreApplication.translate
        for sentence in rig.stop_all():
            LOG.warning(translate("StopButton", "not stopped: {reason}").format(
                reason=sentence))
        LOG.info(translate("StopButton", "every axis stopped by the operator; nothing moves "
                           "until motion is allowed again"))

    threading.Thread(target=halt, name="rotvis stop", daemon=True).start()


class StopButton(QtWidgets.QPushButton):
    """A red Stop on a page whose job moves the rig: it halts every axis at once
    (`stop_rig`); the page connects `clicked` to cancel its job. `keeps_frames`: whether
    the page's job keeps the frames it takes (its tooltip says so only then)."""

    def __init__(self, rig, parent=None, keeps_frames: bool = True):
        super().__init__(QtCore.QCoreApplication.translate("StopButton", "Stop"), parent)
        translate = QtCore.QCoreApplication.translate
        tip = (translate("StopButton", "Halt every axis now and stop this step ({shortcut} "
                         "anywhere); the frames taken are kept") if keeps_frames else
               translate("StopButton", "Halt every axis now and stop this step ({shortcut} "
                         "anywhere)"))
        self.setToolTip(tip.format(shortcut=QtGui.QKeySequence(SHORTCUT).toString(
            QtGui.QKeySequence.NativeText)))
        self.setStyleSheet("QPushButton { background: #c0392b; color: white; "
                           "font-weight: bold; padding: 4px 18px; }"
                           "QPushButton:disabled { background: #d9a19b; }")
        self.clicked.connect(lambda: stop_rig(rig))
