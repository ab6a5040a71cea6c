"""The export dialog: the project's calibration.yaml in another tool's format, through
`core.formats.export.export` as `rotvis export` does: one camera's intrinsics for OpenCV
(FileStorage: .yaml, .xml or .json) or ROS (camera_info YAML), every camera's camera_info
into a folder, or the whole rig (URDF, ROS 2 static transforms, Kalibr camchain, one
OpenCV FileStorage)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from app.gui.i18n import error_sentence, translated
from app.gui.qt import QtCore, QtWidgets
from app.gui.widgets import breakable_path, stale_sentence


@dataclass(frozen=True)
class Choice:
    """One entry of the format list: core.formats.export's format, which cameras it
    writes (ONE: the camera chosen; ALL: every camera; RIG: the whole rig, taking no
    camera), and the name suggested beside calibration.yaml (`{camera}`: the camera
    chosen), a folder's for a format that writes a folder."""

    fmt: str
    cameras: str
    suggested: str
    folder: bool = False


ONE, ALL, RIG = "one", "all", "rig"
CHOICES = {
    "opencv": Choice("opencv", ONE, "{camera}_opencv.yaml"),
    "ros": Choice("ros", ONE, "{camera}_ros.yaml"),
    "ros-all": Choice("ros", ALL, "camera_info", folder=True),
    "urdf": Choice("urdf", RIG, "rig.urdf"),
    "tf": Choice("tf", RIG, "rig_tf.launch.yaml"),
    "kalibr": Choice("kalibr", RIG, "camchain.yaml"),
    "opencv-rig": Choice("opencv-rig", RIG, "rig_opencv.yaml"),
}


class ExportDialog(QtWidgets.QDialog):
    def __init__(self, calibration_file: Path, parent=None):
        from core.calibration.document import Calibration, load_calibration
        from core.errors import RotvisError

        super().__init__(parent)
        self.setWindowTitle(self.tr("Export"))
        self.calibration_file = calibration_file
        try:
            self.calibration, unreadable = load_calibration(calibration_file), ""
        except RotvisError as exc:  # said in the dialog; nothing to export then
            self.calibration, unreadable = Calibration(), error_sentence(exc)
        self.camera = QtWidgets.QComboBox()
        self.camera.addItems(list(self.calibration.cameras))
        self.format = QtWidgets.QComboBox()
        names = {"opencv": self.tr("OpenCV (FileStorage)"),
                 "ros": self.tr("ROS (camera_info)"),
                 "ros-all": self.tr("ROS (camera_info), every camera, into a folder"),
                 "urdf": self.tr("URDF: the rig, with its pan and tilt joints"),
                 "tf": self.tr("ROS 2 static transforms (launch file): every camera"),
                 "kalibr": self.tr("Kalibr camchain: every camera"),
                 "opencv-rig": self.tr("OpenCV (FileStorage): every camera, with R and T")}
        for kind in CHOICES:
            self.format.addItem(names[kind], kind)
        self.path = QtWidgets.QLineEdit()
        self.path.setMinimumWidth(420)
        browse = QtWidgets.QPushButton(self.tr("Browse…"))
        browse.clicked.connect(self.browse)
        file_row = QtWidgets.QHBoxLayout()
        file_row.addWidget(self.path, 1)
        file_row.addWidget(browse)
        self.allow_stale = QtWidgets.QCheckBox(self.tr(
            "Export results that are stale (their inputs changed since)"))
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        self.status.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        self.camera.currentTextChanged.connect(self._suggest)
        self.format.currentTextChanged.connect(self._suggest)
        self.path.textChanged.connect(self._forget_outcome)  # a refusal of another choice
        buttons = QtWidgets.QDialogButtonBox(QtWidgets.QDialogButtonBox.Save
                                             | QtWidgets.QDialogButtonBox.Close)
        buttons.accepted.connect(self.export)
        buttons.rejected.connect(self.reject)
        form = QtWidgets.QFormLayout(self)
        form.addRow(self.tr("Camera"), self.camera)
        form.addRow(self.tr("Format"), self.format)
        self.path_label = QtWidgets.QLabel()
        form.addRow(self.path_label, file_row)
        form.addRow(self.allow_stale)
        form.addRow(self.status)
        form.addRow(buttons)
        self._suggest()
        if unreadable:
            self._say(unreadable)

    def _say(self, text: str) -> None:
        """`text` in the status line, wrapped, the dialog grown to show it whole (a long
        refusal was clipped under the buttons)."""
        self.status.setText(text)
        self.status.setToolTip("")
        layout = self.layout()
        layout.activate()
        needed = layout.totalHeightForWidth(self.width()) if layout.hasHeightForWidth() \
            else layout.totalSizeHint().height()
        if needed > self.height():
            self.resize(self.width(), needed)

    def _forget_outcome(self) -> None:
        self.status.clear()
        self.status.setToolTip("")

    @property
    def choice(self) -> Choice:
        return CHOICES[self.format.currentData()]

    def browse(self) -> None:
        """Choose the file to write (or, for a format that writes a folder, the folder)
        in the system's dialog."""
        if self.choice.folder:
            chosen = QtWidgets.QFileDialog.getExistingDirectory(
                self, self.tr("Export into the folder"), self.path.text())
        else:
            chosen, _ = QtWidgets.QFileDialog.getSaveFileName(
                self, self.tr("Export to"), self.path.text(), self._file_filter())
        if chosen:
            self.path.setText(chosen)

    def _file_filter(self) -> str:
        fmt = self.choice.fmt
        if fmt == "urdf":
            return self.tr("URDF (*.urdf);;All files (*)")
        if fmt in ("opencv", "opencv-rig"):
            return self.tr("YAML, XML or JSON (*.yaml *.yml *.xml *.json);;All files (*)")
        return self.tr("YAML (*.yaml *.yml);;All files (*)")

    def _suggest(self) -> None:
        choice = self.choice
        self.camera.setEnabled(choice.cameras == ONE)
        self.path_label.setText(self.tr("Folder") if choice.folder else self.tr("File"))
        self.path.setText(str(self.calibration_file.with_name(
            choice.suggested.format(camera=self.camera.currentText()))))

    def export(self) -> bool:
        """Write the file (or the folder's files); the outcome as one sentence in the
        dialog."""
        from core.errors import RotvisError, StaleInput
        from core.formats.export import ALL_CAMERAS
        from core.pipeline.exporting import export_checked

        choice = self.choice
        camera = {ONE: self.camera.currentText(), ALL: ALL_CAMERAS, RIG: None}[choice.cameras]
        if choice.cameras == ONE and not camera:
            self._say(self.tr("The calibration has no camera intrinsics to export yet."))
            return False
        try:
            written, stale = export_checked(self.calibration, choice.fmt, self.path.text(),
                                            camera, where=str(self.calibration_file),
                                            allow_stale=self.allow_stale.isChecked())
        except StaleInput as exc:  # the box that exports it anyway, not --allow-stale
            self._say(stale_sentence(exc, box=self.allow_stale.text()))
            return False
        except RotvisError as exc:
            self._say(error_sentence(exc))
            return False
        if choice.folder:
            said = self.tr("Written into {path}: {files}.").format(
                path=breakable_path(self.path.text()), files=", ".join(p.name for p in written))
        else:
            said = self.tr("Written to {path}.").format(path=breakable_path(self.path.text()))
        if stale:
            said += " " + self.tr("Stale, written as asked: {sections}.").format(
                sections="; ".join(translated(s.label) for s in stale))
        self._say(said)
        self.status.setToolTip(self.path.text())
        return True
