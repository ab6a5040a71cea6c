"""The export dialog: one camera's intrinsics from the project's calibration.yaml, for
OpenCV (FileStorage: .yaml, .xml or .json) or ROS (camera_info YAML), through
`core.export.export_camera` as `rotvis export` does."""

from __future__ import annotations

from pathlib import Path

from app.gui.qt import QtWidgets

FORMATS = {"OpenCV (FileStorage)": ("opencv", ".yaml"), "ROS (camera_info)": ("ros", ".yaml")}


class ExportDialog(QtWidgets.QDialog):
    def __init__(self, calibration_file: Path, parent=None):
        from core.calibfile import load_calibration

        super().__init__(parent)
        self.setWindowTitle("Export")
        self.calibration_file = calibration_file
        self.doc = load_calibration(calibration_file)
        self.camera = QtWidgets.QComboBox()
        self.camera.addItems([name for name, entry in self.doc.get("cameras", {}).items()
                              if "camera_matrix" in entry])
        self.format = QtWidgets.QComboBox()
        self.format.addItems(list(FORMATS))
        self.path = QtWidgets.QLineEdit()
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        self.camera.currentTextChanged.connect(self._suggest)
        self.format.currentTextChanged.connect(self._suggest)
        buttons = QtWidgets.QDialogButtonBox(QtWidgets.QDialogButtonBox.Save
                                             | QtWidgets.QDialogButtonBox.Close)
        buttons.accepted.connect(self.export)
        buttons.rejected.connect(self.reject)
        form = QtWidgets.QFormLayout(self)
        form.addRow("Camera", self.camera)
        form.addRow("Format", self.format)
        form.addRow("File", self.path)
        form.addRow(self.status)
        form.addRow(buttons)
        self._suggest()

    def _suggest(self) -> None:
        kind, suffix = FORMATS[self.format.currentText()]
        self.path.setText(str(self.calibration_file.with_name(
            f"{self.camera.currentText()}_{kind}{suffix}")))

    def export(self) -> bool:
        """Write the file; the outcome as one sentence in the dialog."""
        from core.errors import RotvisError
        from core.export import export_camera

        kind, _ = FORMATS[self.format.currentText()]
        if not self.camera.currentText():
            self.status.setText("The calibration has no camera intrinsics to export yet.")
            return False
        try:
            export_camera(self.doc, self.camera.currentText(), kind, self.path.text())
        except RotvisError as exc:
            self.status.setText(str(exc))
            return False
        self.status.setText(f"Written to {self.path.text()}.")
        return True
