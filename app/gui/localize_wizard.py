"""The omnidirectional-localization wizard (seed 001): turn the camera towards the
target, look, capture frames of each position, locate them through the calibrated
axes, and see them around the rig (3D, or a 2D top view where OpenGL is missing), with
the table against reference distances.

The work is `core.acquisition.acquire` (one shot at a time) and `core.pipeline.run_batch
(..., ["localize"])`, as `rotvis acquire` and `rotvis localize` do. On the simulated rig
the operator also places the simulated target (distance, azimuth, elevation).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.gui.job_page import JobPage
from app.gui.qt import QtCore, QtGui, QtWidgets, opengl_available, pyqtgraph
from app.gui.widgets import number_box
from app.gui.worker import JobWorker
from core.jobs import Progress

TARGET = "dots"  # the twin's 7x7 circle grid
SET_FOLDER = "localize-set"


class CapturePage(QtWidgets.QWizardPage):
    """Aim, look, capture: frames of named positions into the project's image set."""

    def __init__(self, project: Path, pool, turntable, rig):
        super().__init__()
        from devices.cameras import TwinLiveCamera

        self.project, self.pool, self.turntable, self.rig = project, pool, turntable, rig
        self.camera = TwinLiveCamera("main", TARGET, turntable, {"pan": "pan", "tilt": "tilt"},
                                     rig=rig)
        self.setTitle(self.tr("Aim and capture"))
        self.setSubTitle(self.tr("Turn the camera towards the target, look, and capture one "
                                 "or more frames of each position."))
        self.distance, self.azimuth, self.elevation = (number_box(1100, 500, 1500, 50, 0),
                                                       number_box(40, -180, 180, 5),
                                                       number_box(5, -30, 30, 1))
        place = QtWidgets.QPushButton(self.tr("Place the simulated target"))
        place.clicked.connect(self.place_target)
        self.pan, self.tilt = number_box(0, -180, 180, 1, 2), number_box(0, -60, 60, 1, 2)
        turn = QtWidgets.QPushButton(self.tr("Turn and look"))
        turn.clicked.connect(self.turn)
        self.view = QtWidgets.QLabel(self.tr("No image yet"))
        self.view.setMinimumSize(420, 320)
        self.view.setAlignment(QtCore.Qt.AlignCenter)
        self.view.setStyleSheet("background: #222; color: #ccc;")
        self.position = QtWidgets.QLineEdit("P01")
        self.capture_button = QtWidgets.QPushButton(self.tr("Capture"))
        self.capture_button.clicked.connect(self.capture)
        self.captured = QtWidgets.QListWidget()
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)

        controls = QtWidgets.QFormLayout()
        target_row = QtWidgets.QHBoxLayout()
        for label, box in ((self.tr("distance (mm)"), self.distance),
                           (self.tr("azimuth"), self.azimuth),
                           (self.tr("elevation"), self.elevation)):
            target_row.addWidget(QtWidgets.QLabel(label))
            target_row.addWidget(box)
        controls.addRow(self.tr("Simulated target"), target_row)
        controls.addRow("", place)
        aim = QtWidgets.QHBoxLayout()
        aim.addWidget(QtWidgets.QLabel(self.tr("pan (deg)")))
        aim.addWidget(self.pan)
        aim.addWidget(QtWidgets.QLabel(self.tr("tilt (deg)")))
        aim.addWidget(self.tilt)
        aim.addWidget(turn)
        controls.addRow(self.tr("Turntable"), aim)
        capture_row = QtWidgets.QHBoxLayout()
        capture_row.addWidget(self.position)
        capture_row.addWidget(self.capture_button)
        controls.addRow(self.tr("Position"), capture_row)
        side = QtWidgets.QVBoxLayout()
        side.addWidget(QtWidgets.QLabel(self.tr("Captured")))
        side.addWidget(self.captured)
        body = QtWidgets.QHBoxLayout()
        body.addWidget(self.view, 2)
        body.addLayout(side, 1)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addLayout(controls)
        layout.addLayout(body, 1)
        layout.addWidget(self.status)
        self.worker = None
        self.frames = 0

    def place_target(self) -> None:
        """Stand the simulated circle grid where asked, facing the rig, and aim at it."""
        from core.twin.rig import TwinTarget, board_facing

        hub = self.rig.turntable.pan.foot(np.zeros(3))
        azimuth, elevation = np.radians([self.azimuth.value(), self.elevation.value()])
        centre = hub + self.distance.value() * np.array(
            [np.sin(azimuth) * np.cos(elevation), -np.sin(elevation),
             np.cos(azimuth) * np.cos(elevation)])
        placed = self.rig.targets[TARGET]
        self.rig.targets[TARGET] = TwinTarget(placed.target, "room",
                                              board_facing(placed.target, centre, hub))
        self.pan.setValue(float(np.degrees(np.arctan2(-centre[0], centre[2]))))
        self.tilt.setValue(float(np.degrees(np.arctan2(-centre[1],
                                                       np.hypot(centre[0], centre[2])))))
        self.status.setText(self.tr("The simulated target stands at [{point_mm}] mm; the "
                                    "turntable readings point at it.").format(
            point_mm=", ".join(f"{v:.0f}" for v in centre)))

    def _run(self, make_job, done) -> None:
        self.worker = JobWorker(make_job)
        self.worker.signals.finished.connect(done)
        self.worker.signals.failed.connect(self._failed)
        self.pool.start(self.worker)

    def turn(self) -> None:
        pan, tilt = self.pan.value(), self.tilt.value()
        turntable, camera = self.turntable, self.camera

        def job():
            yield Progress("turning", 0, 1)
            turntable.move_to("pan", pan)
            turntable.move_to("tilt", tilt)
            return camera.grab().image

        self.status.setText(self.tr("Turning…"))
        self._run(job, self._show)

    def _show(self, image: np.ndarray) -> None:
        from core.detection import NotFound, detect_target

        shown = QtGui.QImage(image.data, image.shape[1], image.shape[0], image.strides[0],
                             QtGui.QImage.Format_Grayscale8).copy()
        try:
            points, _ = detect_target(image, self.rig.targets[TARGET].target)
            found = self.tr("the target is in view ({dots} dots)").format(dots=len(points))
            rgb = shown.convertToFormat(QtGui.QImage.Format_RGB32)
            painter = QtGui.QPainter(rgb)
            painter.setPen(QtGui.QPen(QtGui.QColor("#2ecc71"), 3))
            for u, v in points:
                painter.drawEllipse(QtCore.QPointF(u, v), 6, 6)
            painter.end()
            shown = rgb
        except NotFound:
            found = self.tr("the whole target is not in view")
        self.view.setPixmap(QtGui.QPixmap.fromImage(shown).scaled(
            self.view.size(), QtCore.Qt.KeepAspectRatio, QtCore.Qt.SmoothTransformation))
        self.status.setText(self.tr("At pan {pan_deg:.2f}, tilt {tilt_deg:.2f} deg: "
                                    "{found}.").format(
            pan_deg=self.turntable.position("pan"), tilt_deg=self.turntable.position("tilt"),
            found=found))

    def capture(self) -> None:
        from core.acquisition import PlannedShot, Sequence, acquire

        name = self.position.text().strip()
        if not name:
            self.status.setText(self.tr("Name the position first."))
            return
        shot = PlannedShot(self.frames, "localize", TARGET, ("main",), self.pan.value(),
                           self.tilt.value(), name)
        sequence = Sequence({"driver": "sim", "axes": {"pan": "pan", "tilt": "tilt"}},
                            {"main": {"backend": "twin", "target": TARGET}},
                            {TARGET: self.rig.targets[TARGET].target}, [shot], 0.0)
        folder = self.project / SET_FOLDER
        turntable, camera = self.turntable, self.camera
        self.capture_button.setEnabled(False)
        self._run(lambda: acquire(sequence, folder, turntable, {"main": camera},
                                  simulated=True), lambda _: self._captured(name))

    def _captured(self, name: str) -> None:
        self.frames += 1
        self.capture_button.setEnabled(True)
        self.captured.addItem(self.tr("{name} at pan {pan_deg:.2f}, tilt {tilt_deg:.2f}").format(
            name=name, pan_deg=self.pan.value(), tilt_deg=self.tilt.value()))
        self.completeChanged.emit()

    def _failed(self, sentence: str) -> None:
        self.capture_button.setEnabled(True)
        self.status.setText(sentence)
        self.wizard().log(self.tr("localization: {sentence}").format(sentence=sentence))

    def initializePage(self) -> None:
        import shutil

        shutil.rmtree(self.project / SET_FOLDER, ignore_errors=True)  # a new session
        self.frames = 0
        self.captured.clear()

    def isComplete(self) -> bool:
        return self.frames > 0


class LocatePage(JobPage):
    def __init__(self, project: Path, pool):
        super().__init__(pool, self.tr("Locating"),
                         self.tr("Every position from its frames, through the calibrated "
                                 "axes."), self.tr("localization"))
        self.project = project

    def initializePage(self) -> None:
        project = self.project

        def job():
            from core.calibfile import load_calibration
            from core.imageset import load_imageset
            from core.pipeline import run_batch

            calibration_file = project / "calibration.yaml"
            base = load_calibration(calibration_file) if calibration_file.exists() else {}
            batch = yield from run_batch(load_imageset(project / SET_FOLDER), ["localize"],
                                         base=base)
            return batch

        self.start(job)


class PositionsPage(QtWidgets.QWizardPage):
    """The positions: a table, a view around the rig, and the reference comparison."""

    def __init__(self, project: Path):
        super().__init__()
        self.project = project
        self.setTitle(self.tr("Positions"))
        self.table = QtWidgets.QTableWidget(0, 6)
        self.table.setHorizontalHeaderLabels([self.tr("position"), self.tr("x (mm)"),
                                              self.tr("y (mm)"), self.tr("z (mm)"),
                                              self.tr("± (mm)"), self.tr("frames")])
        self.notice = QtWidgets.QLabel()
        self.notice.setWordWrap(True)
        self.view_holder = QtWidgets.QVBoxLayout()
        reference = QtWidgets.QPushButton(self.tr("Compare with reference distances…"))
        reference.clicked.connect(self._choose_reference)
        self.comparison = QtWidgets.QTableWidget(0, 5)
        self.comparison.setHorizontalHeaderLabels([self.tr("from"), self.tr("to"),
                                                   self.tr("reference (mm)"),
                                                   self.tr("measured (mm)"),
                                                   self.tr("error (mm)")])
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.table)
        layout.addWidget(self.notice)
        layout.addLayout(self.view_holder, 1)
        layout.addWidget(reference, 0, QtCore.Qt.AlignLeft)
        layout.addWidget(self.comparison)
        self.positions: dict = {}
        self.view = None

    def initializePage(self) -> None:
        from core.calibfile import load_calibration, merge_calibration, save_calibration

        batch = self.wizard().page(1).result
        located = batch.calibration["localization"]
        self.positions = located["positions"]
        self.table.setRowCount(len(self.positions))
        for row, (name, p) in enumerate(self.positions.items()):
            for column, text in enumerate([name, *(f"{v:.2f}" for v in p["xyz"]),
                                           f"{p['std_mm']:.3f}", str(p["frames"])]):
                self.table.setItem(row, column, QtWidgets.QTableWidgetItem(text))
        self._draw(np.array([p["xyz"] for p in self.positions.values()]))
        output = self.project / "calibration.yaml"
        existing = load_calibration(output) if output.exists() else {}
        save_calibration(output, merge_calibration(existing, {"localization": located}))
        self.wizard().log(self.tr("localization: {count} position(s); wrote {path}").format(
            count=len(self.positions), path=output))
        self.wizard().written.emit(str(output))

    def _draw(self, xyz: np.ndarray) -> None:
        if self.view is not None:
            self.view.setParent(None)
        self.view = _positions_view(xyz, self.notice)
        self.view_holder.addWidget(self.view)

    def _choose_reference(self) -> None:
        path, _ = QtWidgets.QFileDialog.getOpenFileName(self, self.tr("Reference distances"),
                                                        str(self.project),
                                                        self.tr("CSV (*.csv)"))
        if path:
            self.compare(path)

    def compare(self, path: str) -> None:
        from core.errors import InputError
        from core.localize import read_reference_distances, reference_comparison

        try:
            rows = reference_comparison(self.positions, read_reference_distances(path))
        except InputError as exc:
            self.notice.setText(str(exc))
            return
        self.comparison.setRowCount(len(rows))
        for k, r in enumerate(rows):
            for column, text in enumerate([r["from"], r["to"], f"{r['reference_mm']:.3f}",
                                           f"{r['measured_mm']:.3f}",
                                           f"{r['error_mm']:+.3f} ± {r['std_mm']:.3f}"]):
                self.comparison.setItem(k, column, QtWidgets.QTableWidgetItem(text))


def _positions_view(xyz: np.ndarray, notice: QtWidgets.QLabel) -> QtWidgets.QWidget:
    """The positions around the rig (main frame, mm): 3D with OpenGL, else from above."""
    if opengl_available():
        import pyqtgraph.opengl as gl

        view = gl.GLViewWidget()
        view.addItem(gl.GLGridItem(size=QtGui.QVector3D(3000, 3000, 1),
                                   spacing=QtGui.QVector3D(250, 250, 1)))
        # main frame (x right, y down, z forward) drawn with z up: (x, z, -y)
        points = np.column_stack([xyz[:, 0], xyz[:, 2], -xyz[:, 1]])
        view.addItem(gl.GLScatterPlotItem(pos=points, size=12, color=(0.8, 0.2, 0.1, 1)))
        view.addItem(gl.GLScatterPlotItem(pos=np.zeros((1, 3)), size=16,
                                          color=(0.2, 0.4, 0.8, 1)))
        view.setCameraPosition(distance=4000)
        notice.setText("")
        return view
    plot = pyqtgraph.PlotWidget()
    plot.setAspectLocked(True)
    plot.setLabel("bottom", QtCore.QCoreApplication.translate("PositionsPage", "x (mm)"))
    plot.setLabel("left", QtCore.QCoreApplication.translate("PositionsPage", "z (mm), forward"))
    plot.plot(xyz[:, 0], xyz[:, 2], pen=None, symbol="o", symbolBrush="#c0392b")
    plot.plot([0], [0], pen=None, symbol="s", symbolBrush="#4a7bb7")
    notice.setText(QtCore.QCoreApplication.translate(
        "PositionsPage", "No OpenGL on this display: the positions are shown from above "
        "(x, z) instead of in 3D."))
    return plot


class LocalizeWizard(QtWidgets.QWizard):
    written = QtCore.Signal(str)

    def __init__(self, project: Path, pool, turntable, rig, log, parent=None):
        super().__init__(parent)
        self.log = log
        self.setWindowTitle(self.tr("Omnidirectional localization"))
        self.setWizardStyle(QtWidgets.QWizard.ModernStyle)
        self.addPage(CapturePage(project, pool, turntable, rig))
        self.addPage(LocatePage(project, pool))
        self.addPage(PositionsPage(project))
        self.resize(900, 720)

    def reject(self) -> None:
        for page in (self.page(0), self.page(1)):
            if page.worker is not None:
                page.worker.cancel()
        super().reject()
