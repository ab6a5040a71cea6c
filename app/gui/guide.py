"""The Help menu's guide: the whole calibration in a page, in the window's language — the
order of the wizards, what each needs from the earlier ones, what aligning changes, how to
stop the rig, and where the results are."""

from __future__ import annotations

from app.gui.qt import QtCore, QtGui, QtWidgets
from app.gui.stopping import SHORTCUT


class GuideDialog(QtWidgets.QDialog):
    def __init__(self, parent=None):
        super().__init__(parent)
        self.setWindowTitle(self.tr("The calibration, step by step"))
        self.text = QtWidgets.QTextBrowser()
        self.text.setOpenExternalLinks(False)
        shortcut = QtGui.QKeySequence(SHORTCUT).toString(QtGui.QKeySequence.NativeText)
        self.text.setHtml(self.tr(
            "<h3>The calibration, step by step</h3>"
            "<p>The main window lists every step with its state: <i>not done</i>, "
            "<i>done</i>, <i>stale</i> (an input changed since: take it again) or <i>done "
            "(simulated)</i> (from the digital twin's images). <b>Next</b> opens the wizard "
            "of the first step still needed.</p>"
            "<ol>"
            "<li><b>Camera intrinsics</b>, for the main camera and each auxiliary camera: "
            "show a chessboard to the camera in 15 to 20 poses (tilted, near the corners of "
            "the image), or choose a saved image set.</li>"
            "<li><b>Auxiliary cameras and axes</b>: the four auxiliary cameras watch a "
            "chessboard on the turntable while it turns. It gives the cameras' rig, the main "
            "camera's registration in it, and the pan and tilt axes. Needs the intrinsics of "
            "every camera.</li>"
            "<li><b>Optical centre to pan axis</b>: a pan sweep of the main camera gives the "
            "distance of its optical centre from the pan axis and the move that puts it on "
            "the axis. Needs the main camera's intrinsics. <b>Aligning</b> (with a motorized "
            "stage, or by hand and Verify) moves the camera: the registration, the axes and "
            "the offset become stale, so take the axes again afterwards.</li>"
            "<li><b>Omnidirectional localization</b>: aim at a circle-grid target from each "
            "position, capture, and locate it; compare with reference distances. Needs the "
            "intrinsics and the axes, neither stale.</li>"
            "</ol>"
            "<h4>Stopping</h4>"
            "<p><b>Stop all axes</b> (the red button of the main window, or {shortcut} in "
            "any window) halts every axis at once. The frames taken so far are kept. "
            "Nothing moves again until you press <b>Allow motion</b> or start a step in a "
            "wizard. Closing a wizard while it works asks first.</p>"
            "<h4>Results</h4>"
            "<p>The results panel summarizes each section with its one-sigma uncertainty; "
            "<b>Raw file</b> shows calibration.yaml as written, <b>Report</b> writes an "
            "HTML report, <b>Export</b> writes OpenCV and ROS files. Image sets are kept "
            "in the project folder and never deleted.</p>"
            "<h4>Without hardware</h4>"
            "<p>The simulated rig (the digital twin) stands in for the turntable and the "
            "cameras; everything taken with it is marked simulated.</p>").format(
            shortcut=shortcut))
        close = QtWidgets.QDialogButtonBox(QtWidgets.QDialogButtonBox.Close)
        close.rejected.connect(self.reject)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.text)
        layout.addWidget(close)
        self.resize(640, 620)
        QtCore.QTimer.singleShot(0, self.text.setFocus)
