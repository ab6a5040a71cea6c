"""The auxiliary-cameras-and-axes wizard (seed 001): the image set of the procedure
(intrinsics of every camera, rig shots, register shots, pan and tilt sweeps; saved,
or taken by the simulated rig), the four auxiliary cameras' views side by side, the
rig and the axes fitted, and a view of the cameras and the axes around the rig (3D,
or from above without OpenGL) with the diagnostics an operator acts on.

The work is `core.pipeline.run_batch(..., ["intrinsics", "rig", "axes"])`, as
`rotvis batch` does.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.gui.job_page import JobPage
from app.gui.qt import QtCore, QtGui, QtWidgets, opengl_available, pyqtgraph
from app.gui.widgets import view_3d

AUX = ("aux1", "aux2", "aux3", "aux4")


class SourcePage(QtWidgets.QWizardPage):
    def __init__(self):
        super().__init__()
        self.setTitle(self.tr("The images"))
        self.setSubTitle(self.tr("An image set of seed 001's procedure: intrinsics frames of "
                                 "every camera, rig and register shots, pan and tilt sweeps "
                                 "of the board on the turntable."))
        self.simulated = QtWidgets.QRadioButton(self.tr("Take them on the simulated rig "
                                                        "(about 200 images, a minute)"))
        self.saved = QtWidgets.QRadioButton(self.tr("A saved image set:"))
        self.simulated.setChecked(True)
        self.path = QtWidgets.QLineEdit()
        self.path.setPlaceholderText(self.tr("imageset.yaml or the folder holding it"))
        self.path.textChanged.connect(self.completeChanged)
        self.saved.toggled.connect(self.completeChanged)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.simulated)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.saved)
        row.addWidget(self.path, 1)
        layout.addLayout(row)
        layout.addStretch(1)

    def isComplete(self) -> bool:
        return self.simulated.isChecked() or Path(self.path.text().strip()).exists()


class FitPage(JobPage):
    def __init__(self, project: Path, pool):
        super().__init__(pool, self.tr("Calibrating the rig and the axes"),
                         self.tr("Intrinsics, the rig (chained, then jointly), the "
                                 "registration, the axes (seed 001's pipeline and the joint "
                                 "fit)."), self.tr("axes"))
        self.project = project

    def initializePage(self) -> None:
        source = self.wizard().page(0)
        saved = None if source.simulated.isChecked() else Path(source.path.text().strip())
        project = self.project

        def job():
            from core.imageset import load_imageset
            from core.pipeline import run_batch
            from core.twin.scenarios import simulate

            manifest = saved
            if manifest is None:
                manifest = yield from simulate("rig-and-axes", project / "axes-set")
            imageset = load_imageset(manifest)
            batch = yield from run_batch(imageset, ["intrinsics", "rig", "axes"])
            return imageset, batch

        self.start(job)


class ResultsPage(QtWidgets.QWizardPage):
    def __init__(self, project: Path):
        super().__init__()
        self.project = project
        self.setTitle(self.tr("The rig and the axes"))
        self.views = QtWidgets.QHBoxLayout()
        self.summary = QtWidgets.QLabel()
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        self.notice = QtWidgets.QLabel()
        self.holder = QtWidgets.QVBoxLayout()
        layout = QtWidgets.QVBoxLayout(self)
        layout.addLayout(self.views)
        layout.addWidget(self.summary)
        layout.addWidget(self.notice)
        layout.addLayout(self.holder, 1)
        self.view = None

    def initializePage(self) -> None:
        from core.calibfile import load_calibration, merge_calibration, save_calibration

        imageset, batch = self.wizard().page(1).result
        self._thumbnails(imageset)
        calibration = batch.calibration
        table = calibration["turntable"]
        pan, tilt = table["pan"], table["tilt"]
        self.summary.setText(self.tr(
            "Pan axis ± {pan_deg:.4f}° and ± {pan_mm:.3f} mm, tilt axis ± {tilt_deg:.4f}° and "
            "± {tilt_mm:.3f} mm (in {frame}). Tilt is {skew_deg:.3f}° from perpendicular to "
            "pan and misses it by {miss_mm:.3f} mm. The board points lie {pan_rms_mm:.3f} and "
            "{tilt_rms_mm:.3f} mm from their circles; the turntable's readings err by "
            "{noise_deg:.4f}° (one sigma). {left_out} frame(s) left out as disagreeing.").format(
            pan_deg=pan["direction_std_deg"], pan_mm=pan["point_std_mm"],
            tilt_deg=tilt["direction_std_deg"], tilt_mm=tilt["point_std_mm"],
            frame=table["frame"], skew_deg=table["skew_deg"],
            miss_mm=table["miss_distance_mm"], pan_rms_mm=pan["rms_mm"],
            tilt_rms_mm=tilt["rms_mm"], noise_deg=table["reading_noise_deg"],
            left_out=len(table["frames_left_out"])))
        self._draw(calibration)
        output = self.project / "calibration.yaml"
        existing = load_calibration(output) if output.exists() else {}
        save_calibration(output, merge_calibration(existing, calibration))
        self.wizard().log(self.tr("axes: skew {skew_deg:.3f} deg, miss {miss_mm:.3f} mm; "
                                  "wrote {path}").format(
            skew_deg=table["skew_deg"], miss_mm=table["miss_distance_mm"], path=output))
        self.wizard().written.emit(str(output))

    def _thumbnails(self, imageset) -> None:
        """The first pan-sweep image of each auxiliary camera, with its name."""
        import cv2

        while self.views.count():
            self.views.takeAt(0).widget().setParent(None)
        for name in AUX:
            box = QtWidgets.QGroupBox(name)
            picture = QtWidgets.QLabel(self.tr("no image"))
            picture.setAlignment(QtCore.Qt.AlignCenter)
            picture.setMinimumSize(160, 128)
            frames = imageset.frames_of("axis-pan", name)
            grey = (cv2.imread(str(imageset.path_of(frames[0].image)), cv2.IMREAD_GRAYSCALE)
                    if frames else None)
            if grey is not None:
                image = QtGui.QImage(grey.data, grey.shape[1], grey.shape[0], grey.strides[0],
                                     QtGui.QImage.Format_Grayscale8).copy()
                picture.setPixmap(QtGui.QPixmap.fromImage(image).scaled(
                    200, 160, QtCore.Qt.KeepAspectRatio, QtCore.Qt.SmoothTransformation))
                picture.setToolTip(frames[0].image)
            QtWidgets.QVBoxLayout(box).addWidget(picture)
            self.views.addWidget(box)

    def _draw(self, calibration: dict) -> None:
        from core.axes import board_circles
        from core.kinematics import Axis, Pose

        if self.view is not None:
            self.view.setParent(None)
        to_main = Pose(calibration["main_in_reference"]["R"],
                       calibration["main_in_reference"]["t"]).inverse()
        centres = {"aux1": to_main.t}
        for name in AUX[1:]:
            placed = calibration["cameras"].get(name, {}).get("pose_in_reference")
            if placed:
                centres[name] = to_main.apply(np.asarray(placed["t"], float))
        table = calibration["turntable"]
        lines = {name: Axis(table[name]["direction"], table[name]["point"]) for name in
                 ("pan", "tilt")}
        points = np.array(list(centres.values()) + [np.zeros(3)])
        circles = board_circles(table)  # in main, as the axes
        if opengl_available():
            import pyqtgraph.opengl as gl

            view = view_3d()
            up = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], float)  # main (y down) to z up
            view.addItem(gl.GLScatterPlotItem(pos=points @ up.T, size=14,
                                              color=(0.2, 0.4, 0.8, 1)))
            for name, colour in (("pan", (0.8, 0.2, 0.1, 1)), ("tilt", (0.1, 0.6, 0.2, 1))):
                axis = lines[name]
                ends = np.array([axis.point_mm - 600 * axis.direction,
                                 axis.point_mm + 600 * axis.direction]) @ up.T
                view.addItem(gl.GLLinePlotItem(pos=ends, color=colour, width=3))
                view.addItem(gl.GLLinePlotItem(pos=circles[name] @ up.T, color=colour,
                                               width=1.5))
            self.notice.setText("")
            self.view = view
        else:
            plot = pyqtgraph.PlotWidget()
            plot.setAspectLocked(True)
            plot.addLegend()
            plot.setLabel("bottom", self.tr("x (mm), main camera at zero"))
            plot.setLabel("left", self.tr("z (mm), forward"))
            plot.plot(points[:, 0], points[:, 2], pen=None, symbol="s",
                      symbolBrush="#4a7bb7", name=self.tr("cameras"))
            pan_axis, tilt_axis = lines["pan"], lines["tilt"]
            ends = np.array([tilt_axis.point_mm - 600 * tilt_axis.direction,
                             tilt_axis.point_mm + 600 * tilt_axis.direction])
            plot.plot(ends[:, 0], ends[:, 2], pen=pyqtgraph.mkPen("#27ae60", width=3),
                      name=self.tr("tilt axis"))
            for name, colour in (("pan", "#c0392b"), ("tilt", "#27ae60")):
                plot.plot(circles[name][:, 0], circles[name][:, 2],
                          pen=pyqtgraph.mkPen(colour, width=1, style=QtCore.Qt.DashLine))
            foot = pan_axis.foot(np.zeros(3))  # the pan axis stands up out of this view
            plot.plot([foot[0]], [foot[2]], pen=None, symbol="+", symbolSize=18,
                      symbolPen=pyqtgraph.mkPen("#c0392b", width=3), name=self.tr("pan axis"))
            self.notice.setText(self.tr("No OpenGL on this display: the rig is shown from "
                                        "above (x, z) instead of in 3D."))
            self.view = plot
        self.holder.addWidget(self.view)


class AxesWizard(QtWidgets.QWizard):
    written = QtCore.Signal(str)

    def __init__(self, project: Path, pool, log, parent=None):
        super().__init__(parent)
        self.log = log
        self.setWindowTitle(self.tr("Auxiliary cameras and axes"))
        self.setWizardStyle(QtWidgets.QWizard.ModernStyle)
        self.addPage(SourcePage())
        self.addPage(FitPage(project, pool))
        self.addPage(ResultsPage(project))
        self.resize(900, 720)

    def reject(self) -> None:
        if self.page(1).worker is not None:
            self.page(1).worker.cancel()
        super().reject()
