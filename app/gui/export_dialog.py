"""The export dialog: one camera's intrinsics from the project's calibration.yaml, for
OpenCV (FileStorage: .yaml, .xml or .json) or ROS (camera_info YAML), through
`core.formats.export.export_camera` as `rotvis export` does."""

from __future__ import annotations

from pathlib import Path

from app.gui.qt import QtCore, QtWidgets
from app.gui.widgets import breakable_path

FORMATS = {"opencv": ".yaml", "ros": ".yaml"}  # core.formats.export's format: the file's suffix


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
            self.calibration, unreadable = Calibration(), str(exc)
        self.camera = QtWidgets.QComboBox()
        self.camera.addItems(list(self.calibration.cameras))
        self.format = QtWidgets.QComboBox()
        names = {"opencv": self.tr("OpenCV (FileStorage)"), "ros": self.tr("ROS (camera_info)")}
        for kind in FORMATS:
            self.format.addItem(names[kind], kind)
        self.path = QtWidgets.QLineEdit()
        self.path.setMinimumWidth(420)
        browse = QtWidgets.QPushButton(self.tr("Browse…"))
        browse.clicked.connect(self.browse)
        file_row = QtWidgets.QHBoxLayout()
        file_row.addWidget(self.path, 1)
        file_row.addWidget(browse)
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        self.status.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        self.camera.currentTextChanged.connect(self._suggest)
        self.format.currentTextChanged.connect(self._suggest)
        buttons = QtWidgets.QDialogButtonBox(QtWidgets.QDialogButtonBox.Save
                                             | QtWidgets.QDialogButtonBox.Close)
        buttons.accepted.connect(self.export)
        buttons.rejected.connect(self.reject)
        form = QtWidgets.QFormLayout(self)
        form.addRow(self.tr("Camera"), self.camera)
        form.addRow(self.tr("Format"), self.format)
        form.addRow(self.tr("File"), file_row)
        form.addRow(self.status)
        form.addRow(buttons)
        self._suggest()
        if unreadable:
            self.status.setText(unreadable)

    def browse(self) -> None:
        """Choose the file to write in the system's save dialog."""
        chosen, _ = QtWidgets.QFileDialog.getSaveFileName(
            self, self.tr("Export to"), self.path.text(),
            self.tr("YAML, XML or JSON (*.yaml *.yml *.xml *.json);;All files (*)"))
        if chosen:
            self.path.setText(chosen)

    def _suggest(self) -> None:
        kind = self.format.currentData()
        self.path.setText(str(self.calibration_file.with_name(
            f"{self.camera.currentText()}_{kind}{FORMATS[kind]}")))

    def export(self) -> bool:
        """Write the file; the outcome as one sentence in the dialog."""
        from core.errors import RotvisError
        from core.formats.export import export_camera

        kind = self.format.currentData()
        if not self.camera.currentText():
            self.status.setText(self.tr("The calibration has no camera intrinsics to export "
                                        "yet."))
            return False
        try:
            export_camera(self.calibration, self.camera.currentText(), kind, self.path.text())
        except RotvisError as exc:
            self.status.setText(str(exc))
            return False
        self.status.setText(self.tr("Written to {path}.").format(
            path=breakable_path(self.path.text())))
        self.status.setToolTip(self.path.text())
        return True
