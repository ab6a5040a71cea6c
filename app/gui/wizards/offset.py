"""The optical-centre-distance wizard (seed 000): the planner's sweep for the accuracy
asked, the sweep taken on the rig's turntable (or a saved image set), the distance
with its uncertainty, the azimuth and the move drawn as arrows on the stage's axes;
then the centre put on the axis, by closed-loop alignment with a motorized stage or by
step-by-step instructions for a manual one (each hand move checked by a new sweep),
and the verification plot: the distance after every step against the tolerance. The
result is written to calibration.yaml.

It works on the rig's devices (`devices.rig_devices.RigDevices`: any configured
controller, the twin's cameras or real ones) or on a saved image set. The work is
`core.acquisition.sequences.acquire` (into a new set of the project's for every sweep),
`core.pipeline.batch.run_batch(..., ["offset"])` and `core.procedures.alignment.align`,
as `rotvis acquire`, `rotvis offset` and `rotvis align` do; the results go into
calibration.yaml through `core.project.Project.commit`, and a move of the camera (by the
stage, or by hand before Verify) marks stale what depended on its place.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from app.gui.i18n import error_sentence
from app.gui.plots import label_axes, legend_in_corner
from app.gui.qt import QtCore, QtWidgets, pyqtgraph
from app.gui.stopping import StopButton
from app.gui.widgets import (
    CameraViews,
    TargetRow,
    chosen_path,
    commit_results,
    number_box,
    offer_export,
    show_warnings,
    warnings_label,
)
from app.gui.wizards.base import RigWizard
from app.gui.wizards.job_page import BAR_STEPS, JobPage, progress_text
from app.gui.worker import JobWorker, stopped_sentence
from core.jobs import ACQUIRING, Progress, share
from core.pipeline.context import RunOptions
from core.planning.noises import TYPICAL_CORNER_NOISE_PX, TYPICAL_READING_NOISE_DEG
from core.procedures.alignment import stage_moved
from core.project import moved_by_hand, moved_by_the_alignment

BOARD = "wall"  # the twin's static board before the main camera
CAMERA = "main"
RUN_OPTIONS = RunOptions(by="the offset wizard")
# each measurement of the alignment loop (and each check of a hand move): near the axis
# a short sweep cannot tell the direction across it (core.procedures.alignment)
ALIGNMENT_SWEEP_DEG = [float(a) for a in np.arange(-10.0, 10.5, 2.0)]
ALIGNMENT_MOVES = 4  # the most moves of the stage an alignment makes
ZERO_MM = 0.0005  # a component of the move that rounds to 0.000 mm
# what the plan assumes where the project does not know better (rotvis plan's defaults)
PLAN_OFFSET_MM = 50.0
TILT_AT_ZERO_DEG = 0.05  # a tilt reading within this of 0 is the sweep's tilt


class PlanPage(QtWidgets.QWizardPage):
    """How precise, which sweep (the planner's suggestion), from where."""

    planned = QtCore.Signal()  # the plan (or why there is none) is shown

    def __init__(self, project: Path, pool, devices):
        super().__init__()
        self.project, self.pool, self.devices = project, pool, devices
        self.worker = None
        self.plan_note = ""
        self.setTitle(self.tr("The sweep"))
        self.setSubTitle(self.tr("The camera turns about the pan axis before a static board. "
                                 "Ask for an accuracy: the planner finds the shortest sweep "
                                 "that reaches it."))
        self.accuracy = number_box(0.1, 0.005, 5.0, 0.01, 3)
        self.plan_button = plan = QtWidgets.QPushButton(self.tr("Plan the sweep"))
        plan.clicked.connect(self.plan)
        self.suggestion = QtWidgets.QLabel()
        self.suggestion.setWordWrap(True)
        self.start = number_box(-10, -180, 180, 1, 2)
        self.stop = number_box(10, -180, 180, 1, 2)
        self.step = number_box(1, 0.1, 10, 0.5, 2)
        self.saved = QtWidgets.QLineEdit()
        self.saved.setPlaceholderText(self.tr("optional: a saved image set with offset "
                                              "frames instead of the rig"))
        self.board = TargetRow()
        form = QtWidgets.QFormLayout(self)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.accuracy)
        row.addWidget(plan)
        form.addRow(self.tr("Accuracy (mm, one sigma)"), row)
        form.addRow("", self.suggestion)
        form.addRow(self.tr("Board"), self.board)
        form.addRow(self.tr("From (deg)"), self.start)
        form.addRow(self.tr("To (deg)"), self.stop)
        form.addRow(self.tr("Step (deg)"), self.step)
        form.addRow(self.tr("Or the images of"), self.saved)
        if devices.is_twin(CAMERA):  # the twin's wall board, as it is
            self.board.show_target(devices.rig.targets[BOARD].target, editable=False)

    def target(self):
        """The board the camera sees: the twin's, or the one described here."""
        if self.devices.is_twin(CAMERA):
            return self.devices.rig.targets[BOARD].target
        return self.board.target("board")

    def planning_guesses(self, calibration) -> tuple[float, float, float]:
        """The corner noise (px), the turntable's reading noise (deg) and the offset (mm)
        the plan assumes: the project's calibration where it has them (the camera's RMS,
        the axes' reading noise, an earlier offset), else the twin's or typical ones."""
        camera = calibration.cameras.get(CAMERA)
        noise_px = (camera.rms_px if camera is not None else None) or TYPICAL_CORNER_NOISE_PX
        table, offset = calibration.turntable, calibration.offset
        reading = ((table.reading_noise_deg if table is not None else None)
                   or (self.devices.rig.turntable.reading_noise_deg
                       if self.devices.config.turntable.driver == "sim"
                       else TYPICAL_READING_NOISE_DEG))
        offset_mm = (offset.figures.distance_mm if offset is not None else None) or PLAN_OFFSET_MM
        return float(noise_px), float(reading), float(offset_mm)

    def camera_model(self, calibration):
        """The main camera's intrinsics and what to say of them: the project's
        calibration's; else, on the simulated rig, the twin's camera as it truly is (said
        so: the plan is then only as good as the real calibration will be); else None."""
        found = calibration.cameras.get(CAMERA)
        if found is not None:
            return found.model, ""
        if self.devices.is_twin(CAMERA):
            return self.devices.rig.cameras[CAMERA].model, self.tr(
                "Planned with the simulated camera's true intrinsics: calibration.yaml has "
                "none of the main camera yet.")
        return None, ""

    def plan(self) -> None:
        """The planner's sweep for the accuracy asked, from the geometry that will be shot:
        the board as the main camera sees it now, in the middle of a sweep about the pan
        reading now, at tilt 0 (the sweep's); refused, in one sentence, where the camera
        does not see the whole board or the tilt is not at 0. Worked out off the UI thread
        (it weighs some fifty sweeps: seconds); `planned` is emitted once it is shown."""
        from core.errors import RotvisError
        from core.planning.offset_sweep import plan_offset_sweep
        from core.project import Project

        try:
            calibration = Project(self.project).calibration()
            target = self.target()
        except RotvisError as exc:  # said; the twin's true camera is not used silently
            self.suggestion.setText(error_sentence(exc))
            return
        camera, self.plan_note = self.camera_model(calibration)
        if camera is None:
            self.suggestion.setText(self.tr("The planner needs the main camera's intrinsics: "
                                            "calibrate them first (Camera intrinsics)."))
            return
        noise_px, reading_noise_deg, offset_mm = self.planning_guesses(calibration)
        accuracy, devices = self.accuracy.value(), self.devices

        def job():
            yield Progress("planning", 0, 1)
            pan, tilt = readings_now(devices)
            if abs(tilt) > TILT_AT_ZERO_DEG:
                return Refused(pan, tilt)
            seen = board_seen_now(devices, camera, target)
            if seen is None:
                return Refused(pan, tilt)
            plan = plan_offset_sweep(camera, target, seen, noise_px, accuracy, offset_mm,
                                     reading_noise_deg)
            return plan, round(pan, 2)

        self.plan_button.setEnabled(False)
        self.suggestion.setText(self.tr("Planning…"))
        self.worker = JobWorker(job)
        self.worker.signals.finished.connect(self._planned)
        self.worker.signals.failed.connect(self._not_planned)
        self.pool.start(self.worker)

    def _not_planned(self, sentence: str) -> None:
        self.plan_button.setEnabled(True)
        self.suggestion.setText(sentence)
        self.planned.emit()

    def _planned(self, planned) -> None:
        self.plan_button.setEnabled(True)
        if isinstance(planned, Refused):
            self.suggestion.setText(self.refusal(planned))
        else:
            self.show_plan(*planned)
        self.planned.emit()

    def refusal(self, refused: Refused) -> str:
        """Why no plan is made from the geometry now, and what to do, in one sentence."""
        if abs(refused.tilt_deg) > TILT_AT_ZERO_DEG:
            return self.tr("The sweep turns pan at tilt 0 and the tilt reads {tilt_deg:.2f}°: "
                           "turn it to 0 (Rig, Home the turntable), then plan again.").format(
                tilt_deg=refused.tilt_deg)
        return self.tr("The main camera does not see the whole board at pan {pan_deg:.2f}°: "
                       "turn the turntable or move the board until it does, then plan "
                       "again.").format(pan_deg=refused.pan_deg)

    def show_plan(self, result, centre_deg: float) -> None:
        """The plan, a sweep about the pan reading `centre_deg` (deg) where the camera sees
        the board now."""
        note = f" {self.plan_note}" if self.plan_note else ""
        note += " " + self.tr("The board as the camera sees it now.")
        if not result.options:
            self.suggestion.setText(self.tr("The camera does not see the whole board in any "
                                            "sweep the planner tries: check the board and "
                                            "its distance."))
            return
        if result.chosen is None:
            best = min(result.options, key=lambda o: o.distance_std_mm)
            self.suggestion.setText(self.tr(
                "No sweep reaches {accuracy_mm:g} mm; the best is ±{range_deg:g}° about pan "
                "{centre_deg:.2f}° in {step_deg:g}° steps ({std_mm:.3f} mm).").format(
                accuracy_mm=self.accuracy.value(), range_deg=best.range_deg,
                centre_deg=centre_deg, step_deg=best.step_deg,
                std_mm=best.distance_std_mm) + note)
            chosen = best
        else:
            chosen = result.chosen
            self.suggestion.setText(self.tr(
                "±{range_deg:g}° about pan {centre_deg:.2f}° in {step_deg:g}° steps: "
                "{frames} frames, {std_mm:.3f} mm expected (one sigma).").format(
                range_deg=chosen.range_deg, centre_deg=centre_deg, step_deg=chosen.step_deg,
                frames=chosen.frames, std_mm=chosen.distance_std_mm) + note)
        self.start.setValue(centre_deg - chosen.range_deg)
        self.stop.setValue(centre_deg + chosen.range_deg)
        self.step.setValue(chosen.step_deg)

    def validatePage(self) -> bool:
        """The board described must be one (a real camera's): else say why, stay here."""
        from core.errors import InputError

        try:
            self.target()
        except InputError as exc:
            self.suggestion.setText(error_sentence(exc))
            return False
        return True

    def angles(self) -> list[float]:
        """The sweep's pan readings (deg)."""
        start, stop, step = self.start.value(), self.stop.value(), self.step.value()
        return [float(a) for a in np.round(np.arange(start, stop + step / 2, step), 6)]


class MeasurePage(JobPage):
    """The sweep taken and the distance fitted. A sweep the rig stopped part way keeps
    its frames; measuring again with the same sweep takes only the rest."""

    def __init__(self, project: Path, pool, devices):
        super().__init__(pool, self.tr("Measuring"),
                         self.tr("The turntable turns, the camera takes the board, the fit "
                                 "finds the axis."), self.tr("offset"), rig=devices)
        self.project, self.devices = project, devices
        self.views = CameraViews([CAMERA])
        self.layout().insertLayout(3, self.views)
        self.sequence = None

    def initializePage(self) -> None:
        from core.project import Project

        plan = self.wizard().page(0)
        saved = plan.saved.text().strip() and str(chosen_path(plan.saved.text()))
        angles, target = plan.angles(), plan.target()
        project, devices = Project(self.project), self.devices
        # a sweep stopped part way is completed; any other sweep gets a new set
        self.folder = None if saved else project.resumable_set(
            "offset", lambda folder: _stopped_part_way(folder, angles, target))
        folder = Path(saved) if saved else self.folder
        self.planned = len(angles)
        self.views.show_image(CAMERA, None)
        sequence = self.sequence = None if saved else sweep_sequence(angles, devices, target)

        def job():
            from core.formats.imageset import load_imageset
            from core.pipeline.batch import run_batch

            base = project.calibration()
            if sequence is not None:
                yield from share(take_sweep(folder, sequence, devices), 0.0, ACQUIRING)
            batch = yield from share(run_batch(load_imageset(folder), base, ["offset"],
                                               RUN_OPTIONS),
                                     0.0 if sequence is None else ACQUIRING, 1.0)
            return batch

        self.start(job)
        self.worker.signals.progress.connect(self._shot_taken)

    def _shot_taken(self, progress: Progress) -> None:
        """The main camera's image of the shot just taken."""
        if progress.stage != "acquiring" or self.sequence is None:
            return
        if 0 < progress.done <= len(self.sequence.shots):
            shot = self.sequence.shots[progress.done - 1]
            self.views.show_image(CAMERA, self.folder / shot.image(CAMERA))


@dataclass(frozen=True)
class Refused:
    """No plan from the geometry now: the turntable's readings (deg). The tilt not at 0,
    or else the main camera not seeing the whole board there."""

    pan_deg: float
    tilt_deg: float


def readings_now(devices) -> tuple[float, float]:
    """The turntable's pan and tilt readings now (deg; tilt 0 without a tilt axis)."""
    axes = devices.turntable_axes
    return (devices.turntable.position(axes["pan"]),
            devices.turntable.position(axes["tilt"]) if "tilt" in axes else 0.0)


def board_seen_now(devices, model, target):
    """The board's pose in the main camera (x_camera = R x_board + t, mm) from an image
    taken now, by PnP with the intrinsics `model`; None when the camera does not see the
    whole board (a camera that takes no image raises its DeviceError)."""
    from core.detection.points import NotFound, detect_target
    from core.geometry.pnp import board_pose

    image = devices.camera(CAMERA, BOARD).grab().image
    try:
        points, ids, _ = detect_target(image, target)
    except NotFound:
        return None
    return board_pose(model, target, ids, points)


def _stopped_part_way(folder: Path, angles_deg: list[float], target) -> bool:
    """Whether the set in `folder` is this very sweep (same board, every frame at its
    planned reading) stopped before its end."""
    from core.errors import RotvisError
    from core.formats.imageset import load_imageset

    try:
        imageset = load_imageset(folder / "imageset.yaml")
    except (RotvisError, OSError):
        return False
    frames = imageset.frames
    return (0 < len(frames) < len(angles_deg) and imageset.targets.get(BOARD) == target
            and all(f.shot is not None and 0 <= f.shot < len(angles_deg)
                    and f.pan_deg is not None and abs(f.pan_deg - angles_deg[f.shot]) < 0.05
                    for f in frames))


def sweep_sequence(angles_deg: list[float], devices, target):
    """The offset sweep as `rotvis acquire` takes it: the rig's turntable at each reading
    (the controller's own axis names), its main camera taking the board."""
    from core.acquisition.sequences import pan_sweep

    return pan_sweep("offset", BOARD, target, CAMERA, devices.config.cameras[CAMERA],
                     angles_deg, devices.sequence_turntable(), devices.settle_s)


def take_sweep(folder: Path, sequence, devices):
    """`sequence` on the rig into `folder` (a new set, or this sweep stopped part way,
    which is completed), the image set written after every frame; a job returning the
    manifest."""
    from core.acquisition.sequences import acquire

    camera = devices.camera(CAMERA, BOARD)
    manifest = yield from acquire(sequence, folder, devices.turntable, {CAMERA: camera},
                                  simulated=devices.takes_simulated(CAMERA))
    return manifest


class ResultPage(QtWidgets.QWizardPage):
    """The distance and the move, drawn; the alignment (with the motorized stage, or by
    hand and verified), its verification plot; the file written."""

    def __init__(self, project: Path, pool, devices):
        super().__init__()
        self.project, self.pool, self.devices = project, pool, devices
        self.motorized = devices.stage is not None
        self.setTitle(self.tr("Result"))
        self.summary = QtWidgets.QLabel()
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        self.plot = pyqtgraph.PlotWidget()
        self.plot.setAspectLocked(True)
        x_axis, z_axis = (devices.stage_axes.get(c) for c in "xz")
        label_axes(self.plot,
                   self.tr("camera x (mm), stage axis {axis}").format(axis=x_axis)
                   if x_axis else self.tr("camera x (mm)"),
                   self.tr("camera z (mm), stage axis {axis}").format(axis=z_axis)
                   if z_axis else self.tr("camera z (mm)"))

        self.tolerance = number_box(0.2, 0.005, 10.0, 0.05, 3)
        self.tolerance.valueChanged.connect(lambda _: self._draw_verification())
        self.align_button = QtWidgets.QPushButton(self.tr("Align with the stage"))
        self.align_button.clicked.connect(self.align)
        # the alignment (a motorized stage) keeps no frames; a check's sweep (by hand) does
        self.stop_button = StopButton(devices, keeps_frames=not self.motorized)
        self.stop_button.clicked.connect(self._stop)
        self.stop_button.setEnabled(False)
        self.progress = QtWidgets.QProgressBar()
        self.progress.setRange(0, BAR_STEPS)
        self.progress.setTextVisible(False)  # its chunk drew over the stage's words
        self.progress.setVisible(False)
        self.stage = QtWidgets.QLabel()  # the stage under way, beside the bar
        self.stage.setVisible(False)
        self.instructions = QtWidgets.QLabel()
        self.instructions.setWordWrap(True)
        self.instructions.setTextFormat(QtCore.Qt.RichText)
        self.verify_button = QtWidgets.QPushButton(self.tr("Verify"))
        self.verify_button.setToolTip(self.tr("After moving the camera: a new sweep, and the "
                                              "distance measured again"))
        self.verify_button.clicked.connect(self.verify)
        self.align_button.setVisible(self.motorized)
        self.instructions.setVisible(not self.motorized)
        self.verify_button.setVisible(not self.motorized)
        self.alignment = QtWidgets.QListWidget()
        self.alignment.setMaximumHeight(110)
        self.alignment.setWordWrap(True)  # a long sentence wraps instead of scrolling
        self.alignment.setHorizontalScrollBarPolicy(QtCore.Qt.ScrollBarAlwaysOff)
        self.alignment.setResizeMode(QtWidgets.QListView.Adjust)
        self.verification = pyqtgraph.PlotWidget()
        label_axes(self.verification, self.tr("step"),
                   self.tr("distance from the pan axis (mm)"))
        self.verification.getAxis("bottom").setTickSpacing(1, 1)  # whole steps
        legend_in_corner(self.verification, right=True, top=True)  # distances fall
        self.error_bars = self.verification_points = self.tolerance_line = None

        controls = QtWidgets.QHBoxLayout()
        controls.addWidget(QtWidgets.QLabel(self.tr("Tolerance (mm)")))
        controls.addWidget(self.tolerance)
        controls.addWidget(self.align_button)
        controls.addWidget(self.verify_button)
        controls.addWidget(self.stop_button)
        controls.addWidget(self.progress, 1)
        controls.addWidget(self.stage, 1)
        controls.addStretch(1)
        plots = QtWidgets.QHBoxLayout()
        plots.addWidget(self.plot, 1)
        plots.addWidget(self.verification, 1)
        self.warnings = warnings_label()
        self.written = QtWidgets.QLabel()
        self.written.setWordWrap(True)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.warnings)
        layout.addWidget(self.written)
        layout.addLayout(plots, 1)
        layout.addWidget(self.instructions)
        layout.addLayout(controls)
        layout.addWidget(self.alignment)
        self.worker = None
        self._log: list[dict] = []  # the running loop's measurements
        self.aligned = None  # the loop's AlignmentResult
        self.history: list[tuple[int, float, float]] = []  # step, distance, sigma (mm)
        self.verifications = 0
        self._busy = False  # an alignment or a check runs

    def initializePage(self) -> None:
        from core.calibration.document import Calibration
        from core.pipeline.offset import summarize
        from core.project import Project

        batch = self.wizard().page(1).result
        show_warnings(self.warnings, batch.warnings, self.wizard().log)
        offset = batch.steps["offset"].section("offset")
        [shown] = summarize(Calibration().with_results([offset]), None)
        move = offset.figures.move_camera_mm
        std = offset.figures.distance_std_mm
        self.summary.setText(self.tr(
            "The optical centre is {distance} from the pan axis, at azimuth {azimuth}. Move "
            "the camera by x {x_mm:+.3f}, y {y_mm:+.3f}, z {z_mm:+.3f} mm (its own axes) to "
            "put it on the axis.").format(
            distance=shown.figure("offset.distance").text,
            azimuth=shown.figure("offset.azimuth").text, x_mm=move[0], y_mm=move[1],
            z_mm=move[2]))
        self._draw_move(move)
        self.aligned = None
        self.alignment.clear()
        self.verifications = 0
        self.history = ([] if self.motorized
                        else [(0, offset.figures.distance_mm, std or 0.0)])
        self._draw_verification()
        self._instruct(move, offset.figures.distance_mm)
        commit_results(self.wizard(), Project(self.project), batch.sections, self.written,
                       "offset")

    # --- the move ----------------------------------------------------------------------

    def _draw_move(self, move) -> None:
        """The optical centre at the origin, the pan axis where the move ends, and the
        move as one arrow along each of the stage's axes (camera x, then z)."""
        x_mm, z_mm = float(move[0]), float(move[2])
        self.plot.clear()
        # the legend where the arrows leave room: at (0, z), the corner they do not pass
        legend_in_corner(self.plot, right=x_mm <= 0, top=z_mm > 0)
        self.plot.plot([0], [0], symbol="o", symbolBrush="#4a7bb7", pen=None,
                       name=self.tr("optical centre"))
        self.plot.plot([x_mm], [z_mm], symbol="+", symbolSize=16, pen=None,
                       symbolPen="#c0392b", name=self.tr("pan axis"))
        legs = ((0.0, 0.0, x_mm, 0.0, "#c0392b",
                 self.tr("along x: {move_mm:+.3f} mm").format(move_mm=x_mm)),
                (x_mm, 0.0, x_mm, z_mm, "#d68910",
                 self.tr("along z: {move_mm:+.3f} mm").format(move_mm=z_mm)))
        for x0, y0, x1, y1, colour, name in legs:
            if abs(x1 - x0) + abs(y1 - y0) < ZERO_MM:
                continue
            self.plot.plot([x0, x1], [y0, y1], pen=pyqtgraph.mkPen(colour, width=2),
                           name=name)
            self.plot.addItem(pyqtgraph.ArrowItem(
                pos=(x1, y1), angle=180 + np.degrees(np.arctan2(-(y1 - y0), x1 - x0)),
                headLen=18, brush=colour, pen=colour))

    def _instruct(self, move, distance_mm: float) -> None:
        """For a manual stage: how far to move along the camera's x and z, which way."""
        if self.motorized:
            return
        if distance_mm <= self.tolerance.value():
            self.instructions.setText(self.tr(
                "<b>The optical centre is on the pan axis</b> (within the tolerance): "
                "nothing to move."))
            return
        x_mm, z_mm = float(move[0]), float(move[2])
        self.instructions.setText(self.tr(
            "<b>Move the camera on its manual stage</b> (directions as the camera looks at "
            "the board):<ol><li>{along_x}</li><li>{along_z}</li><li>Press <b>Verify</b>: "
            "the turntable sweeps again and the distance is measured anew.</li></ol>").format(
            along_x=self._along_x(x_mm), along_z=self._along_z(z_mm)))

    def _along_x(self, x_mm: float) -> str:
        if abs(x_mm) < ZERO_MM:
            return self.tr("Along its x axis: no move.")
        if x_mm > 0:
            return self.tr("Along its x axis: {distance_mm:.3f} mm to the right "
                           "(+x).").format(distance_mm=x_mm)
        return self.tr("Along its x axis: {distance_mm:.3f} mm to the left "
                       "(−x).").format(distance_mm=-x_mm)

    def _along_z(self, z_mm: float) -> str:
        if abs(z_mm) < ZERO_MM:
            return self.tr("Along its z axis (the optical axis): no move.")
        if z_mm > 0:
            return self.tr("Along its z axis (the optical axis): {distance_mm:.3f} mm "
                           "forward, towards the board (+z).").format(distance_mm=z_mm)
        return self.tr("Along its z axis (the optical axis): {distance_mm:.3f} mm "
                       "backward, away from the board (−z).").format(distance_mm=-z_mm)

    # --- the verification plot ---------------------------------------------------------

    def _draw_verification(self) -> None:
        """The distance (± 1σ) after every step, and the tolerance as a line."""
        self.verification.clear()
        tolerance = self.tolerance.value()
        self.tolerance_line = pyqtgraph.InfiniteLine(
            pos=tolerance, angle=0, pen=pyqtgraph.mkPen("#27ae60", width=2,
                                                        style=QtCore.Qt.DashLine),
            label=self.tr("tolerance {tolerance_mm:.3f} mm").format(tolerance_mm=tolerance),
            labelOpts={"position": 0.9, "color": "#27ae60", "anchors": [(1, 1), (1, 1)]})
        self.verification.addItem(self.tolerance_line)
        if not self.history:
            self.error_bars = self.verification_points = None
            return
        steps, distances, sigmas = (np.array(column, float) for column in zip(*self.history,
                                                                               strict=True))
        self.error_bars = pyqtgraph.ErrorBarItem(x=steps, y=distances, top=sigmas,
                                                 bottom=sigmas, beam=0.15,
                                                 pen=pyqtgraph.mkPen("#4a7bb7", width=2))
        self.verification.addItem(self.error_bars)
        self.verification_points = self.verification.plot(
            steps, distances, pen=pyqtgraph.mkPen("#4a7bb7"), symbol="o",
            symbolBrush="#4a7bb7", name=self.tr("distance ± 1σ"))

    # --- motorized: the closed loop ----------------------------------------------------

    def align(self) -> None:
        from core.errors import RotvisError
        from core.procedures.alignment import align
        from core.project import Project

        try:
            in_use = Project(self.project).calibration_file.in_use()
        except RotvisError as exc:
            self._failed(error_sentence(exc))
            return
        model = in_use.calibration.cameras.get(CAMERA)
        if model is None:
            self._failed(self.tr("{file} has no intrinsics of the main camera: calibrate them "
                                 "first (Camera intrinsics).").format(file=in_use.path.name))
            return
        model = model.model
        devices, target = self.devices, self.wizard().page(0).target()
        tolerance = self.tolerance.value()
        self._running(True)
        self.alignment.clear()
        self.aligned = None
        self.history = []
        self._draw_verification()
        log: list[dict] = []  # filled as it measures: kept if a device fails half way
        self._log = log

        def job():
            camera = devices.camera(CAMERA, BOARD)
            result = yield from align(devices.turntable, devices.pan_axis, devices.stage,
                                      devices.stage_axes, camera, model, target,
                                      ALIGNMENT_SWEEP_DEG, tolerance_mm=tolerance,
                                      max_steps=ALIGNMENT_MOVES, settle_s=devices.settle_s, log=log)
            return result

        self.worker = JobWorker(job, keeps_frames=False)
        self.worker.signals.progress.connect(lambda *_: self._show(log))
        self.worker.signals.progress.connect(self._progressed)
        self.worker.signals.finished.connect(self._aligned)
        self.worker.signals.failed.connect(self._failed)
        self.worker.signals.cancelled.connect(lambda: self._failed(stopped_sentence(False)))
        self.pool.start(self.worker)

    def _running(self, running: bool) -> None:
        """While the rig moves, no second job: neither button, nor Back (a new sweep), nor
        Finish (it would close the wizard and stop the rig); Stop and the progress
        instead. Starting one allows motion again after a Stop."""
        if running:
            self.devices.allow_motion()
        self._busy = running
        self.completeChanged.emit()  # no Finish while it runs (the wizard asks isComplete)
        self.align_button.setEnabled(not running)
        self.verify_button.setEnabled(not running)
        self.stop_button.setEnabled(running)
        self.progress.setVisible(running)
        self.progress.setValue(0)
        self.stage.setVisible(running)
        self.stage.clear()
        self.wizard().button(QtWidgets.QWizard.BackButton).setEnabled(not running)
        self.wizard().button(QtWidgets.QWizard.FinishButton).setEnabled(not running)

    def isComplete(self) -> bool:
        return not self._busy

    def _progressed(self, progress: Progress) -> None:
        """The whole job's fraction on the bar, the stage's own count beside it."""
        self.progress.setValue(round(progress.fraction * BAR_STEPS))
        self.stage.setText(progress_text(progress.stage, progress.done, progress.total))

    def _stop(self) -> None:
        """Stop pressed (the axes are halted by the button itself): the job ends too."""
        if self.worker is not None:
            self.worker.cancel()
        self.stop_button.setEnabled(False)
        stopping = QtCore.QCoreApplication.translate("JobPage", "Stopping…")  # its words
        self.alignment.addItem(stopping)
        self.stage.setText(stopping)

    def _show(self, log: list[dict]) -> None:
        """The loop's measurements so far (core.procedures.alignment's log), listed and plotted."""
        entries = list(log)
        for e in entries[len(self.history):]:
            self.alignment.addItem(self.tr(
                "step {step}: {distance_mm:.3f} ± {std_mm:.3f} mm from the axis").format(
                step=e["step"], distance_mm=e["distance_mm"], std_mm=e["distance_std_mm"]))
            by_hand = {c: v for c, v in e["left_for_the_operator_mm"].items()
                       if c in "xz" and abs(v) >= ZERO_MM}  # y: along the axis, no matter
            if by_hand:
                self.alignment.addItem(self.tr(
                    "the stage has no axis along the camera's {axes}: move it by hand "
                    "({moves})").format(axes=", ".join(by_hand), moves=", ".join(
                        f"{c} {v:+.3f} mm" for c, v in by_hand.items())))
        self.history = [(e["step"], e["distance_mm"], e["distance_std_mm"] or 0.0)
                        for e in entries]
        self._draw_verification()

    def _aligned(self, result) -> None:
        self._show(result.log)
        self._log = []  # the loop is over: nothing of it is left to record
        self.aligned = result
        self._running(False)
        self.alignment.addItem(
            (self.tr("Aligned: {distance_mm:.3f} mm from the axis") if result.converged else
             self.tr("Not aligned: {distance_mm:.3f} mm from the axis")).format(
                distance_mm=result.distance_mm))
        self.wizard().log(self.tr("alignment: {distance_mm:.3f} mm after {moves} moves").format(
            distance_mm=result.distance_mm, moves=len(result.log) - 1))
        if len(result.log) > 1:  # the stage moved the camera
            self._camera_moved(moved_by_the_alignment(CAMERA))
        if result.converged:  # the offset where it now stands, checked by the last sweep
            self._commit_aligned(result)

    def _commit_aligned(self, result) -> None:
        """The converged loop's last sweep as the offset of the camera's new place, with
        its verification: the chain's alignment done."""
        from core.errors import RotvisError
        from core.pipeline.offset import aligned_offset
        from core.project import Project

        project = Project(self.project)
        try:
            calibration = project.calibration()
        except RotvisError as exc:
            reason = error_sentence(exc)
        else:
            measured, camera = calibration.offset, calibration.cameras.get(CAMERA)
            reason = None if measured is not None and camera is not None else self.tr(
                "calibration.yaml no longer holds the main camera's intrinsics and offset")
        if reason is not None:
            self.wizard().log(self.tr("alignment: the offset where it left the camera is not "
                                      "written: {reason}").format(reason=reason))
            return
        section = aligned_offset(measured, camera.model, self.wizard().page(0).target(),
                                 result, RUN_OPTIONS.by)
        commit_results(self.wizard(), project, [section], self.written, "offset")

    def _camera_moved(self, because: str) -> None:
        """The main camera moved (`because`: a reason of `core.project`'s): what depended on
        its place (the registration, the axes in its frame, the offset, the positions) is
        made stale in calibration.yaml, and said."""
        from core.errors import RotvisError
        from core.project import Project

        try:
            written = Project(self.project).calibration_file.record_camera_moved(CAMERA,
                                                                                 because)
        except RotvisError as exc:
            self.wizard().log(self.tr("alignment: the move is not recorded: {reason}").format(
                reason=error_sentence(exc)))
            return
        warning = self.tr("The main camera has moved: the registration, the axes and the "
                          "offset in calibration.yaml are of its old place and now marked "
                          "stale; take the axes again before localizing.")
        self.alignment.addItem(warning)
        self.wizard().log(warning)
        self.wizard().written.emit(str(written.path))

    def _failed(self, sentence: str) -> None:
        moved = self.motorized and stage_moved(self._log, self.devices.stage,
                                               self.devices.stage_axes)
        if self.motorized and self._log:
            self._show(self._log)  # what was measured before the failure
        self._running(False)
        self.alignment.addItem(sentence)
        self.wizard().log(self.tr("alignment: {sentence}").format(sentence=sentence))
        if moved:
            self._camera_moved(moved_by_the_alignment(CAMERA, stopped=True))
        self._log = []

    # --- manual: moved by hand, then verified ------------------------------------------

    def verify(self) -> None:
        """A new sweep (the alignment loop's), the distance measured again."""
        from core.project import Project

        devices, target = self.devices, self.wizard().page(0).target()
        number = self.verifications + 1
        project = Project(self.project)
        self._camera_moved(moved_by_hand(CAMERA))  # what the operator did before Verify
        folder = project.new_set("offset")

        def job():
            from core.formats.imageset import load_imageset
            from core.pipeline.batch import run_batch

            base = project.calibration()
            yield from share(take_sweep(folder, sweep_sequence(ALIGNMENT_SWEEP_DEG, devices,
                                                               target), devices),
                             0.0, ACQUIRING)
            batch = yield from share(run_batch(load_imageset(folder), base, ["offset"],
                                               RUN_OPTIONS), ACQUIRING, 1.0)
            return batch

        self._running(True)
        self.alignment.addItem(self.tr("Verifying: a new sweep…"))
        self.worker = JobWorker(job)
        self.worker.signals.progress.connect(self._progressed)
        self.worker.signals.finished.connect(lambda offset: self._verified(number, offset))
        self.worker.signals.failed.connect(self._failed)
        self.worker.signals.cancelled.connect(lambda: self._failed(stopped_sentence()))
        self.pool.start(self.worker)

    def _verified(self, number: int, batch) -> None:
        from core.project import Project

        self._running(False)
        self.verifications = number
        offset = batch.steps["offset"].section("offset")
        commit_results(self.wizard(), Project(self.project), batch.sections, self.written,
                       "offset")  # the offset of the camera's new place
        distance, std = offset.figures.distance_mm, offset.figures.distance_std_mm or 0.0
        self.history.append((number, distance, std))
        self._draw_verification()
        self.alignment.addItem(self.tr(
            "check {number}: {distance_mm:.3f} ± {std_mm:.3f} mm from the axis").format(
            number=number, distance_mm=distance, std_mm=std))
        self._instruct(offset.figures.move_camera_mm, distance)
        self.wizard().log(self.tr("alignment: check {number}, {distance_mm:.3f} mm from the "
                                  "axis").format(number=number, distance_mm=distance))


class OffsetWizard(RigWizard):
    """On the rig's `devices` (`devices.rig_devices.RigDevices`)."""

    def __init__(self, project: Path, pool, devices, log, parent=None):
        super().__init__(log, devices, parent)
        self.setWindowTitle(self.tr("Optical centre to pan axis"))
        self.addPage(PlanPage(project, pool, devices))
        self.addPage(MeasurePage(project, pool, devices))
        self.addPage(ResultPage(project, pool, devices))
        self.resize(900, 720)
        offer_export(self, project)
