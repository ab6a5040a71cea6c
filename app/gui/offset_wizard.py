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

BOARD = "wall"  # the twin's static board before the main camera
# each measurement of the alignment loop: near the axis a short sweep cannot tell the
# direction across it (core.alignment)
ALIGNMENT_SWEEP_DEG = [float(a) for a in np.arange(-10.0, 10.5, 2.0)]


class PlanPage(QtWidgets.QWizardPage):
    """How precise, which sweep (the planner's suggestion), from where."""

    def __init__(self, rig):
        super().__init__()
        self.rig = rig
        self.setTitle(self.tr("The sweep"))
        self.setSubTitle(self.tr("The camera turns about the pan axis before a static board. "
                                 "Ask for an accuracy: the planner finds the shortest sweep "
                                 "that reaches it."))
        self.accuracy = number_box(0.05, 0.005, 5.0, 0.01, 3)
        plan = QtWidgets.QPushButton(self.tr("Plan the sweep"))
        plan.clicked.connect(self.plan)
        self.suggestion = QtWidgets.QLabel()
        self.suggestion.setWordWrap(True)
        self.start = number_box(-10, -60, 60, 1, 2)
        self.stop = number_box(10, -60, 60, 1, 2)
        self.step = number_box(1, 0.1, 10, 0.5, 2)
        self.saved = QtWidgets.QLineEdit()
        self.saved.setPlaceholderText(self.tr("optional: a saved image set with offset "
                                              "frames instead of the rig"))
        form = QtWidgets.QFormLayout(self)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.accuracy)
        row.addWidget(plan)
        form.addRow(self.tr("Accuracy (mm, one sigma)"), row)
        form.addRow("", self.suggestion)
        form.addRow(self.tr("From (deg)"), self.start)
        form.addRow(self.tr("To (deg)"), self.stop)
        form.addRow(self.tr("Step (deg)"), self.step)
        form.addRow(self.tr("Or the images of"), self.saved)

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
            self.suggestion.setText(self.tr(
                "No sweep reaches {accuracy_mm:g} mm; the best is ±{range_deg:g}° in "
                "{step_deg:g}° steps ({std_mm:.3f} mm).").format(
                accuracy_mm=self.accuracy.value(), range_deg=best.range_deg,
                step_deg=best.step_deg, std_mm=best.distance_std_mm))
            chosen = best
        else:
            chosen = result.chosen
            self.suggestion.setText(self.tr(
                "±{range_deg:g}° in {step_deg:g}° steps: {frames} frames, {std_mm:.3f} mm "
                "expected (one sigma).").format(
                range_deg=chosen.range_deg, step_deg=chosen.step_deg, frames=chosen.frames,
                std_mm=chosen.distance_std_mm))
        self.start.setValue(-chosen.range_deg)
        self.stop.setValue(chosen.range_deg)
        self.step.setValue(chosen.step_deg)


class MeasurePage(JobPage):
    """The sweep taken and the distance fitted."""

    def __init__(self, project: Path, pool, turntable, stage):
        super().__init__(pool, self.tr("Measuring"),
                         self.tr("The turntable turns, the camera takes the board, the fit "
                                 "finds the axis."), self.tr("offset"))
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
        self.setTitle(self.tr("Result"))
        self.summary = QtWidgets.QLabel()
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        self.plot = pyqtgraph.PlotWidget()
        self.plot.setAspectLocked(True)
        self.plot.setLabel("bottom", self.tr("camera x (mm)"))
        self.plot.setLabel("left", self.tr("camera z (mm)"))
        self.plot.addLegend()
        self.align_button = QtWidgets.QPushButton(self.tr("Align with the stage"))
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
        distance = f"{offset['distance_mm']:.3f}" + (f" ± {std:.3f}" if std is not None
                                                     else "")
        self.summary.setText(self.tr(
            "The optical centre is {distance} mm from the pan axis, at azimuth "
            "{azimuth_deg:.2f}°. Move the camera by x {x_mm:+.3f}, y {y_mm:+.3f}, "
            "z {z_mm:+.3f} mm (its own axes) to put it on the axis.").format(
            distance=distance, azimuth_deg=offset["azimuth_deg"], x_mm=move[0], y_mm=move[1],
            z_mm=move[2]))
        self.plot.clear()
        self.plot.plot([0], [0], symbol="o", symbolBrush="#4a7bb7", pen=None,
                       name=self.tr("optical centre"))
        self.plot.plot([move[0]], [move[2]], symbol="+", symbolSize=16, pen=None,
                       symbolPen="#c0392b", name=self.tr("pan axis"))
        self.plot.addItem(pyqtgraph.ArrowItem(pos=(move[0], move[2]),
                                              angle=180 + np.degrees(np.arctan2(-move[2],
                                                                                move[0])),
                                              headLen=18, brush="#c0392b"))
        self.plot.plot([0, move[0]], [0, move[2]], pen=pyqtgraph.mkPen("#c0392b", width=2),
                       name=self.tr("the move"))
        output = self.project / "calibration.yaml"
        existing = load_calibration(output) if output.exists() else {}
        save_calibration(output, merge_calibration(existing, {"offset": offset}))
        self.wizard().log(self.tr("offset: {distance_mm:.3f} mm; wrote {path}").format(
            distance_mm=offset["distance_mm"], path=output))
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
            self.alignment.addItem(self.tr(
                "step {step}: {distance_mm:.3f} ± {std_mm:.3f} mm from the axis").format(
                step=e["step"], distance_mm=e["distance_mm"], std_mm=e["distance_std_mm"]))

    def _aligned(self, result) -> None:
        self._show(result.log)
        self.aligned = result
        self.align_button.setEnabled(True)
        self.alignment.addItem(
            (self.tr("Aligned: {distance_mm:.3f} mm from the axis") if result.converged else
             self.tr("Not aligned: {distance_mm:.3f} mm from the axis")).format(
                distance_mm=result.distance_mm))
        self.wizard().log(self.tr("alignment: {distance_mm:.3f} mm after {moves} moves").format(
            distance_mm=result.distance_mm, moves=len(result.log) - 1))

    def _failed(self, sentence: str) -> None:
        self.align_button.setEnabled(True)
        self.alignment.addItem(sentence)
        self.wizard().log(self.tr("alignment: {sentence}").format(sentence=sentence))


class OffsetWizard(QtWidgets.QWizard):
    written = QtCore.Signal(str)

    def __init__(self, project: Path, pool, turntable, stage, rig, log, parent=None):
        super().__init__(parent)
        self.log = log
        self.setWindowTitle(self.tr("Optical centre to pan axis"))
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
