"""The camera-intrinsics wizard, on a saved image set (or one the simulated rig takes):
choose the set, calibrate with progress and cancel, see every camera's result with its
uncertainties and the per-view errors (outliers marked), and write calibration.yaml.

All the work is `core.pipeline.run_batch(..., ["intrinsics"])`, as `rotvis intrinsics`
does; this file only shows it.
"""

from __future__ import annotations

from pathlib import Path

from app.gui.job_page import JobPage
from app.gui.qt import QtCore, QtWidgets, pyqtgraph
from app.gui.worker import JobWorker

TITLE = "Camera intrinsics"


class SourcePage(QtWidgets.QWizardPage):
    """Which image set: a manifest or its folder, or one the simulated rig renders."""

    def __init__(self, project: Path, pool: QtCore.QThreadPool):
        super().__init__()
        self.project, self.pool = project, pool
        self.setTitle("The images")
        self.setSubTitle("An image set with intrinsics frames (imageset.yaml), or let the "
                         "simulated rig take 15 views of a chessboard.")
        self.path = QtWidgets.QLineEdit()
        self.path.setPlaceholderText("imageset.yaml or the folder holding it")
        self.path.textChanged.connect(self.completeChanged)
        browse = QtWidgets.QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        self.simulate_button = QtWidgets.QPushButton("Take them on the simulated rig")
        self.simulate_button.clicked.connect(self._simulate)
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.path, 1)
        row.addWidget(browse)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addLayout(row)
        layout.addWidget(self.simulate_button, 0, QtCore.Qt.AlignLeft)
        layout.addWidget(self.status)
        layout.addStretch(1)
        self.worker = None

    def _browse(self) -> None:
        folder = QtWidgets.QFileDialog.getExistingDirectory(self, "The image set's folder",
                                                            str(self.project))
        if folder:
            self.path.setText(folder)

    def _simulate(self) -> None:
        from core.twin.scenarios import simulate

        folder = self.project / "simulated-intrinsics"
        self.simulate_button.setEnabled(False)
        self.status.setText("The simulated rig is taking the images…")
        self.worker = JobWorker(lambda: simulate("intrinsics", folder))
        self.worker.signals.progress.connect(
            lambda stage, done, total: self.status.setText(f"{stage}: {done} of {total}"))
        self.worker.signals.finished.connect(self._simulated)
        self.worker.signals.failed.connect(self._failed)
        self.pool.start(self.worker)

    def _simulated(self, manifest) -> None:
        self.simulate_button.setEnabled(True)
        self.status.setText(f"Taken: {manifest} (simulated; every result from it says so).")
        self.path.setText(str(manifest))

    def _failed(self, sentence: str) -> None:
        self.simulate_button.setEnabled(True)
        self.status.setText(sentence)

    def isComplete(self) -> bool:
        text = self.path.text().strip()
        return bool(text) and Path(text).exists()


class RunPage(JobPage):
    """The calibration running."""

    def __init__(self, pool: QtCore.QThreadPool):
        super().__init__(pool, "Calibrating", "Detecting the target in every image, then "
                         "Zhang's method with outlier rejection.", "intrinsics")

    def initializePage(self) -> None:
        from core.imageset import load_imageset
        from core.pipeline import run_batch

        source = self.wizard().page(0).path.text().strip()

        def job():
            imageset = load_imageset(source)
            report = yield from run_batch(imageset, ["intrinsics"])
            return imageset, report

        self.start(job)


class ResultsPage(QtWidgets.QWizardPage):
    """Each camera's intrinsics with their one-sigma, the per-view errors, and the file."""

    def __init__(self, project: Path):
        super().__init__()
        self.project = project
        self.setTitle("Results")
        self.table = QtWidgets.QTableWidget(0, 7)
        self.table.setHorizontalHeaderLabels(["camera", "fx (px)", "fy (px)", "cx (px)",
                                              "cy (px)", "RMS (px)", "views"])
        self.table.horizontalHeader().setStretchLastSection(True)
        self.plot = pyqtgraph.PlotWidget()
        self.plot.setLabel("left", "RMS error (px)")
        self.plot.setLabel("bottom", "view")
        self.plot.setMinimumHeight(180)
        self.written = QtWidgets.QLabel()
        self.written.setWordWrap(True)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.table)
        layout.addWidget(QtWidgets.QLabel("Per-view error (red: rejected as outliers)"))
        layout.addWidget(self.plot, 1)
        layout.addWidget(self.written)

    def initializePage(self) -> None:
        from core.calibfile import load_calibration, merge_calibration, save_calibration

        imageset, batch = self.wizard().page(1).result
        results = batch.steps["intrinsics"].intrinsics
        self.table.setRowCount(len(results))
        self.plot.clear()
        for row, (name, r) in enumerate(results.items()):
            k, std = r.camera.camera_matrix, r.camera_matrix_std_px
            cells = [name] + [f"{k[i, j]:.2f} ± {std[key]:.2f}" for key, (i, j) in
                              (("fx", (0, 0)), ("fy", (1, 1)), ("cx", (0, 2)),
                               ("cy", (1, 2)))] + [f"{r.rms_px:.3f}", str(r.views_used)]
            for column, text in enumerate(cells):
                self.table.setItem(row, column, QtWidgets.QTableWidgetItem(text))
            if row == 0:
                kept = list(r.per_view_rms_px.values())
                rejected = list(r.rejected_views.values())
                self.plot.addItem(pyqtgraph.BarGraphItem(x=list(range(len(kept))), height=kept,
                                                         width=0.7, brush="#4a7bb7"))
                if rejected:
                    self.plot.addItem(pyqtgraph.BarGraphItem(
                        x=list(range(len(kept), len(kept) + len(rejected))), height=rejected,
                        width=0.7, brush="#c0392b"))
        self.table.resizeColumnsToContents()
        output = self.project / "calibration.yaml"
        existing = load_calibration(output) if output.exists() else {}
        save_calibration(output, merge_calibration(existing, batch.calibration))
        self.written.setText(f"Written to {output}"
                             + (" (from simulated images)" if "simulated" in imageset.extra
                                else ""))
        self.wizard().log(f"intrinsics: wrote {output}")
        self.wizard().written.emit(str(output))


class IntrinsicsWizard(QtWidgets.QWizard):
    written = QtCore.Signal(str)  # the calibration file, when it has been written

    def __init__(self, project: Path, pool: QtCore.QThreadPool, log, parent=None):
        super().__init__(parent)
        self.log = log
        self.setWindowTitle(TITLE)
        self.setWizardStyle(QtWidgets.QWizard.ModernStyle)
        self.addPage(SourcePage(project, pool))
        self.addPage(RunPage(pool))
        self.addPage(ResultsPage(project))
        self.resize(760, 560)

    def reject(self) -> None:
        running = self.page(1).worker
        if running is not None:
            running.cancel()
        super().reject()
