"""The main window: the rig (simulated unless hardware is configured, and always saying
which), the project folder, the wizards, the results so far, and the log.

Settings (the project folder) are kept between runs with QSettings.
"""

from __future__ import annotations

import logging
from pathlib import Path

from app.gui.qt import QtCore, QtGui, QtWidgets

LOG = logging.getLogger("rotvis")


class LogPane(QtWidgets.QPlainTextEdit):
    """The log: what every step did, and the details of what went wrong."""

    line = QtCore.Signal(str)  # from any thread: appended on the UI thread

    def __init__(self):
        super().__init__()
        self.setReadOnly(True)
        self.setMaximumBlockCount(5000)
        self.line.connect(self.appendPlainText)


class _ToPane(logging.Handler):
    def __init__(self, pane: LogPane):
        super().__init__(logging.INFO)
        self.pane = pane
        self.setFormatter(logging.Formatter("%(asctime)s %(message)s", "%H:%M:%S"))

    def emit(self, record: logging.LogRecord) -> None:
        self.pane.line.emit(self.format(record))


class MainWindow(QtWidgets.QMainWindow):
    """On the simulated rig: this version has no hardware configuration yet."""

    def __init__(self, settings: QtCore.QSettings | None = None):
        super().__init__()
        self.settings = settings or QtCore.QSettings("rotvis", "rotvis")
        self.pool = QtCore.QThreadPool()
        self.simulated = True
        self._open_rig()
        self.setWindowTitle("rotvis — simulated rig")
        self.resize(1000, 680)

        self.log_pane = LogPane()
        self._handler = _ToPane(self.log_pane)
        LOG.addHandler(self._handler)
        LOG.setLevel(logging.INFO)

        rig = QtWidgets.QGroupBox("Rig")
        rig_layout = QtWidgets.QVBoxLayout(rig)
        self.rig_label = QtWidgets.QLabel(
            "Simulated rig: the digital twin (no hardware configured). Everything taken "
            "with it is marked simulated.")
        self.rig_label.setWordWrap(True)
        self.rig_label.setStyleSheet("color: #a04000; font-weight: bold;")
        rig_layout.addWidget(self.rig_label)

        project = QtWidgets.QGroupBox("Project")
        project_layout = QtWidgets.QHBoxLayout(project)
        self.project_label = QtWidgets.QLabel()
        self.project_label.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        change = QtWidgets.QPushButton("Change…")
        change.clicked.connect(self._choose_project)
        project_layout.addWidget(self.project_label, 1)
        project_layout.addWidget(change)

        wizards = QtWidgets.QGroupBox("Wizards")
        wizards_layout = QtWidgets.QVBoxLayout(wizards)
        self.intrinsics_button = QtWidgets.QPushButton("Camera intrinsics…")
        self.intrinsics_button.clicked.connect(self.open_intrinsics)
        wizards_layout.addWidget(self.intrinsics_button)
        self.axes_button = QtWidgets.QPushButton("Auxiliary cameras and axes…")
        self.axes_button.clicked.connect(self.open_axes)
        wizards_layout.addWidget(self.axes_button)
        self.offset_button = QtWidgets.QPushButton("Optical centre to pan axis…")
        self.offset_button.clicked.connect(self.open_offset)
        wizards_layout.addWidget(self.offset_button)
        self.localize_button = QtWidgets.QPushButton("Omnidirectional localization…")
        self.localize_button.clicked.connect(self.open_localize)
        wizards_layout.addWidget(self.localize_button)
        wizards_layout.addStretch(1)

        self.results = QtWidgets.QPlainTextEdit()
        self.results.setReadOnly(True)
        self.export_button = QtWidgets.QPushButton("Export…")
        self.export_button.clicked.connect(self.open_export)
        results_box = QtWidgets.QGroupBox("Results so far (calibration.yaml)")
        results_layout = QtWidgets.QVBoxLayout(results_box)
        results_layout.addWidget(self.results)
        results_layout.addWidget(self.export_button, 0, QtCore.Qt.AlignRight)

        left = QtWidgets.QWidget()
        left_layout = QtWidgets.QVBoxLayout(left)
        for box in (rig, project, wizards):
            left_layout.addWidget(box)
        upper = QtWidgets.QSplitter()
        upper.addWidget(left)
        upper.addWidget(results_box)
        upper.setStretchFactor(1, 1)
        log_box = QtWidgets.QGroupBox("Log")
        QtWidgets.QVBoxLayout(log_box).addWidget(self.log_pane)
        main = QtWidgets.QSplitter(QtCore.Qt.Vertical)
        main.addWidget(upper)
        main.addWidget(log_box)
        main.setStretchFactor(0, 3)
        self.setCentralWidget(main)

        default = Path.home() / "rotvis-project"
        self.set_project(Path(self.settings.value("project", str(default))))
        LOG.info("rotvis started on the simulated rig")

    def _open_rig(self) -> None:
        """The rig's devices, built once and handed to every wizard (no globals)."""
        from core.twin.rig import default_rig
        from devices.sim_motion import sim_stage, sim_turntable

        self.rig = default_rig()
        self.turntable, self.stage = sim_turntable(), sim_stage()

    # --- the project -------------------------------------------------------------------

    @property
    def project(self) -> Path:
        return self._project

    def set_project(self, folder: Path) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        self._project = folder
        self.settings.setValue("project", str(folder))
        self.project_label.setText(str(folder))
        self.show_results()

    def _choose_project(self) -> None:
        folder = QtWidgets.QFileDialog.getExistingDirectory(self, "Project folder",
                                                            str(self.project))
        if folder:
            self.set_project(Path(folder))

    def show_results(self) -> None:
        path = self.project / "calibration.yaml"
        self.results.setPlainText(path.read_text() if path.exists() else
                                  "Nothing calibrated in this project yet.")
        self.export_button.setEnabled(path.exists())

    def open_export(self):
        """The export dialog for the project's calibration (OpenCV, ROS)."""
        from app.gui.export_dialog import ExportDialog

        dialog = ExportDialog(self.project / "calibration.yaml", self)
        dialog.show()
        return dialog

    # --- wizards -----------------------------------------------------------------------

    def _shown(self, wizard):
        """Show a wizard; the results pane follows whatever it writes."""
        wizard.written.connect(lambda _: self.show_results())
        wizard.show()
        return wizard

    def open_intrinsics(self):
        from app.gui.intrinsics_wizard import IntrinsicsWizard

        return self._shown(IntrinsicsWizard(self.project, self.pool, LOG.info, self))

    def open_axes(self):
        from app.gui.axes_wizard import AxesWizard

        return self._shown(AxesWizard(self.project, self.pool, LOG.info, self))

    def open_offset(self):
        from app.gui.offset_wizard import OffsetWizard

        return self._shown(OffsetWizard(self.project, self.pool, self.turntable, self.stage,
                                        self.rig, LOG.info, self))

    def open_localize(self):
        from app.gui.localize_wizard import LocalizeWizard

        return self._shown(LocalizeWizard(self.project, self.pool, self.turntable, self.rig,
                                          LOG.info, self))

    def closeEvent(self, event: QtGui.QCloseEvent) -> None:
        LOG.removeHandler(self._handler)
        self.pool.waitForDone(5000)
        super().closeEvent(event)
