"""The optical-centre-distance wizard (seed 000): the planner's sweep for the accuracy
asked, the sweep taken on the rig's turntable (or a saved image set), the distance
with its uncertainty, the azimuth and the move drawn on the camera's axes, and
closed-loop alignment with the rig's stage; the result written to calibration.yaml.

The work is `core.acquisition.acquire`, `core.pipeline.run_batch(..., ["offset"])` and
`core.alignment.align`, as `rotvis acquire`, `rotvis offset` and `rotvis align` do.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.gui.job_page import JobPage
from app.gui.qt import QtCore, QtWidgets, pyqtgraph
from app.gui.widgets import number_box
from app.gui.worker import JobWorker

TITLE = "Optical centre to pan axis"
BOARD = "wall"  # the twin's static board before the main camera
# each measurement of the alignment loop: near the axis a short sweep cannot tell the
# direction across it (core.alignment)
ALIGNMENT_SWEEP_DEG = [float(a) for a in np.arange(-10.0, 10.5, 2.0)]


class PlanPage(QtWidgets.QWizardPage):
    """How precise, which sweep (the planner's suggestion), from where."""

    def __init__(self, rig):
        super().__init__()
        self.rig = rig
        self.setTitle("The sweep")
        self.setSubTitle("The camera turns about the pan axis before a static board. Ask "
                         "for an accuracy: the planner finds the shortest sweep that "
                         "reaches it.")
        self.accuracy = number_box(0.05, 0.005, 5.0, 0.01, 3)
        plan = QtWidgets.QPushButton("Plan the sweep")
        plan.clicked.connect(self.plan)
        self.suggestion = QtWidgets.QLabel()
        self.suggestion.setWordWrap(True)
        self.start = number_box(-10, -60, 60, 1, 2)
        self.stop = number_box(10, -60, 60, 1, 2)
        self.step = number_box(1, 0.1, 10, 0.5, 2)
        self.saved = QtWidgets.QLineEdit()
        self.saved.setPlaceholderText("optional: a saved image set with offset frames "
                                      "instead of the rig")
        form = QtWidgets.QFormLayout(self)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.accuracy)
        row.addWidget(plan)
        form.addRow("Accuracy (mm, one sigma)", row)
        form.addRow("", self.suggestion)
        form.addRow("From (deg)", self.start)
        form.addRow("To (deg)", self.stop)
        form.addRow("Step (deg)", self.step)
        form.addRow("Or the images of", self.saved)

    def plan(self) -> None:
        from core.offset_plan import plan_offset_sweep

        camera = self.rig.cameras["main"].model
        board = self.rig.targets[BOARD]
        distance = float(np.linalg.norm(board.pose_in_world.apply(
            board.target.object_points().mean(axis=0))))
        result = plan_offset_sweep(camera, board.target, distance, 0.1,
                                   self.accuracy.value())
        if result.chosen is None:
            best = min(result.options, key=lambda o: o.distance_std_mm)
            self.suggestion.setText(f"No sweep reaches {self.accuracy.value():g} mm; the best "
                                    f"is ±{best.range_deg:g}° in {best.step_deg:g}° steps "
                                    f"({best.distance_std_mm:.3f} mm).")
            chosen = best
        else:
            chosen = result.chosen
            self.suggestion.setText(f"±{chosen.range_deg:g}° in {chosen.step_deg:g}° steps: "
                                    f"{chosen.frames} frames, {chosen.distance_std_mm:.3f} mm "
                                    "expected (one sigma).")
        self.start.setValue(-chosen.range_deg)
        self.stop.setValue(chosen.range_deg)
        self.step.setValue(chosen.step_deg)


class MeasurePage(JobPage):
    """The sweep taken and the distance fitted."""

    def __init__(self, project: Path, pool, turntable, stage):
        super().__init__(pool, "Measuring", "The turntable turns, the camera takes the "
                         "board, the fit finds the axis.", "offset")
        self.project, self.turntable, self.stage = project, turntable, stage

    def initializePage(self) -> None:
        plan = self.wizard().page(0)
        saved = plan.saved.text().strip()
        angles = {"from": plan.start.value(), "to": plan.stop.value(),
                  "step": plan.step.value()}
        project, turntable, stage = self.project, self.turntable, self.stage

        def job():
            from core.calibfile import load_calibration
            from core.imageset import load_imageset
            from core.pipeline import run_batch

            calibration_file = project / "calibration.yaml"
            base = load_calibration(calibration_file) if calibration_file.exists() else {}
            if saved:
                folder = Path(saved)
            else:
                folder = project / "offset-sweep"
                yield from _take_sweep(folder, angles, turntable, stage)
            batch = yield from run_batch(load_imageset(folder), ["offset"], base=base)
            return batch

        self.start(job)


def _take_sweep(folder: Path, angles: dict, turntable, stage):
    """The sweep on the rig: its turntable turns, the twin's main camera (riding the
    stage) takes the board; a job, as `rotvis acquire`."""
    import shutil

    from core.acquisition import acquire, pan_sweep
    from devices.cameras import TwinLiveCamera

    shutil.rmtree(folder, ignore_errors=True)  # a new sweep, not the last one resumed
    camera = TwinLiveCamera("main", BOARD, turntable, {"pan": "pan", "tilt": "tilt"},
                            stage=stage, stage_axes={"x": "x", "z": "z"})
    readings = np.arange(angles["from"], angles["to"] + angles["step"] / 2, angles["step"])
    sequence = pan_sweep("offset", BOARD, camera.rig.targets[BOARD].target, "main",
                         {"backend": "twin", "target": BOARD}, list(readings),
                         {"driver": "sim", "axes": {"pan": "pan", "tilt": "tilt"}})
    manifest = yield from acquire(sequence, folder, turntable, {"main": camera},
                                  simulated=True)
    return manifest


class ResultPage(QtWidgets.QWizardPage):
    """The distance and the move, drawn; alignment with the stage; the file written."""

    def __init__(self, project: Path, pool, turntable, stage):
        super().__init__()
        self.project, self.pool, self.turntable, self.stage = project, pool, turntable, stage
        self.setTitle("Result")
        self.summary = QtWidgets.QLabel()
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        self.plot = pyqtgraph.PlotWidget()
        self.plot.setAspectLocked(True)
        self.plot.setLabel("bottom", "camera x (mm)")
        self.plot.setLabel("left", "camera z (mm)")
        self.plot.addLegend()
        self.align_button = QtWidgets.QPushButton("Align with the stage")
        self.align_button.clicked.connect(self.align)
        self.alignment = QtWidgets.QListWidget()
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.plot, 1)
        layout.addWidget(self.align_button, 0, QtCore.Qt.AlignLeft)
        layout.addWidget(self.alignment)
        self.worker = None
        self.aligned = None

    def initializePage(self) -> None:
        from core.calibfile import load_calibration, merge_calibration, save_calibration

        batch = self.wizard().page(1).result
        offset = batch.calibration["offset"]
        move = offset["move_camera_mm"]
        std = offset.get("distance_std_mm")
        self.summary.setText(
            f"The optical centre is {offset['distance_mm']:.3f}"
            + (f" ± {std:.3f}" if std is not None else "") + " mm from the pan axis, at "
            f"azimuth {offset['azimuth_deg']:.2f}°. Move the camera by x {move[0]:+.3f}, "
            f"y {move[1]:+.3f}, z {move[2]:+.3f} mm (its own axes) to put it on the axis.")
        self.plot.clear()
        self.plot.plot([0], [0], symbol="o", symbolBrush="#4a7bb7", pen=None,
                       name="optical centre")
        self.plot.plot([move[0]], [move[2]], symbol="+", symbolSize=16, pen=None,
                       symbolPen="#c0392b", name="pan axis")
        self.plot.addItem(pyqtgraph.ArrowItem(pos=(move[0], move[2]),
                                              angle=180 + np.degrees(np.arctan2(-move[2],
                                                                                move[0])),
                                              headLen=18, brush="#c0392b"))
        self.plot.plot([0, move[0]], [0, move[2]], pen=pyqtgraph.mkPen("#c0392b", width=2),
                       name="the move")
        output = self.project / "calibration.yaml"
        existing = load_calibration(output) if output.exists() else {}
        save_calibration(output, merge_calibration(existing, {"offset": offset}))
        self.wizard().log(f"offset: {offset['distance_mm']:.3f} mm; wrote {output}")
        self.wizard().written.emit(str(output))

    def align(self) -> None:
        from core.alignment import align
        from core.calibfile import camera_model, load_calibration
        from devices.cameras import TwinLiveCamera

        calibration = load_calibration(self.project / "calibration.yaml")
        model = camera_model(calibration, "main")
        camera = TwinLiveCamera("main", BOARD, self.turntable, {"pan": "pan", "tilt": "tilt"},
                                stage=self.stage, stage_axes={"x": "x", "z": "z"})
        self.align_button.setEnabled(False)
        self.alignment.clear()
        log: list[dict] = []
        self.worker = JobWorker(lambda: align(
            self.turntable, "pan", self.stage, {"x": "x", "z": "z"}, camera, model,
            camera.rig.targets[BOARD].target, ALIGNMENT_SWEEP_DEG, tolerance_mm=0.2,
            max_steps=4, settle_s=0.0, log=log))
        self.worker.signals.progress.connect(lambda *_: self._show(log))
        self.worker.signals.finished.connect(self._aligned)
        self.worker.signals.failed.connect(self._failed)
        self.pool.start(self.worker)

    def _show(self, log: list[dict]) -> None:
        while self.alignment.count() < len(log):
            e = log[self.alignment.count()]
            self.alignment.addItem(f"step {e['step']}: {e['distance_mm']:.3f} ± "
                                   f"{e['distance_std_mm']:.3f} mm from the axis")

    def _aligned(self, result) -> None:
        self._show(result.log)
        self.aligned = result
        self.align_button.setEnabled(True)
        self.alignment.addItem(("Aligned: " if result.converged else "Not aligned: ")
                               + f"{result.distance_mm:.3f} mm from the axis")
        self.wizard().log(f"alignment: {result.distance_mm:.3f} mm after "
                          f"{len(result.log) - 1} moves")

    def _failed(self, sentence: str) -> None:
        self.align_button.setEnabled(True)
        self.alignment.addItem(sentence)
        self.wizard().log(f"alignment: {sentence}")


class OffsetWizard(QtWidgets.QWizard):
    written = QtCore.Signal(str)

    def __init__(self, project: Path, pool, turntable, stage, rig, log, parent=None):
        super().__init__(parent)
        self.log = log
        self.setWindowTitle(TITLE)
        self.setWizardStyle(QtWidgets.QWizard.ModernStyle)
        self.addPage(PlanPage(rig))
        self.addPage(MeasurePage(project, pool, turntable, stage))
        self.addPage(ResultPage(project, pool, turntable, stage))
        self.resize(800, 640)

    def reject(self) -> None:
        for page in (self.page(1), self.page(2)):
            if page.worker is not None:
                page.worker.cancel()
        super().reject()
