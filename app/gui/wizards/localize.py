"""The omnidirectional-localization wizard (seed 001): turn the camera towards the
target, look, capture frames of each position, locate them through the calibrated
axes, and see them around the rig (3D, or a 2D top view where OpenGL is missing), with
the table against reference distances.

It works on the rig's devices (`devices.rig_devices.RigDevices`: any configured
controller, turned to a reading or jogged in steps, the twin's camera or a real one).
The work is `core.acquisition.sequences.acquire` (one shot at a time, into a new set of
the project's from the first capture on) and `core.pipeline.batch.run_batch(...,
["localize"])`, as `rotvis acquire` and `rotvis localize` do; stale or missing axes or
intrinsics are said on the capture page as it opens, with the wizard that takes them
again, and Capture refuses them (Locate would). The boxes show where the axes stand
after every move, a stopped one too. The positions go into calibration.yaml through
`core.project.Project.commit`. When the main camera is the twin's, the operator also
places the simulated target (distance, azimuth, elevation).
"""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np

from app.gui import plots
from app.gui.i18n import error_sentence, translated
from app.gui.qt import QtCore, QtGui, QtWidgets, opengl_available, pyqtgraph
from app.gui.stopping import StopButton
from app.gui.widgets import (
    TargetRow,
    commit_results,
    fit_rows,
    number_box,
    offer_export,
    show_warnings,
    stale_sentence,
    view_3d,
    warnings_label,
)
from app.gui.wizards.base import RigWizard
from app.gui.wizards.job_page import JobPage
from app.gui.worker import JobWorker
from core.jobs import Progress
from core.pipeline.context import RunOptions

TARGET = "dots"  # the twin's 7x7 circle grid
RUN_OPTIONS = RunOptions(by="the localization wizard")
JOG_STEPS_DEG = (0.1, 1.0, 10.0)


class CapturePage(QtWidgets.QWizardPage):
    """Aim (turn to a reading, or jog pan and tilt), look, capture: frames of named
    positions into the project's image set. On the rig's `devices`: the turntable by its
    controller's axis names, the main camera; the simulated target's placement only when
    that camera is the twin's (it moves the twin's target)."""

    def __init__(self, project: Path, pool, devices):
        super().__init__()
        self.project, self.pool, self.devices = project, pool, devices
        self.turntable, self.rig = devices.turntable, devices.rig
        self.axes = devices.turntable_axes  # pan, tilt -> the controller's names
        self.twin = devices.is_twin("main")
        self.camera = None  # opened with the page
        self._no_camera = ""  # why it did not open
        self.setTitle(self.tr("Aim and capture"))
        self.setSubTitle(self.tr("Turn the camera towards the target, look, and capture one "
                                 "or more frames of each position."))
        self.distance, self.azimuth, self.elevation = (number_box(1100, 500, 1500, 50, 0),
                                                       number_box(40, -180, 180, 5),
                                                       number_box(5, -30, 30, 1))
        place = QtWidgets.QPushButton(self.tr("Place the simulated target"))
        place.clicked.connect(self.place_target)
        self.pan, self.tilt = number_box(0, -180, 180, 1, 2), number_box(0, -60, 60, 1, 2)
        self.turn_button = QtWidgets.QPushButton(self.tr("Turn and look"))
        self.turn_button.clicked.connect(self.turn)
        self.stop_button = StopButton(devices)
        self.jog_step = QtWidgets.QComboBox()
        for step in JOG_STEPS_DEG:
            self.jog_step.addItem(self.tr("{step_deg:g}°").format(step_deg=step), step)
        self.jog_step.setCurrentIndex(JOG_STEPS_DEG.index(1.0))
        self.jog_buttons = {}
        for name, sign, text in (("pan", -1, self.tr("◀ pan −")), ("pan", 1, self.tr("pan + ▶")),
                                 ("tilt", -1, self.tr("▼ tilt −")),
                                 ("tilt", 1, self.tr("tilt + ▲"))):
            button = QtWidgets.QPushButton(text)
            button.clicked.connect(lambda _=False, n=name, s=sign: self.jog(n, s))
            button.setEnabled(name in self.axes)
            self.jog_buttons[(name, sign)] = button
        self.tilt.setEnabled("tilt" in self.axes)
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
        self.refusal = QtWidgets.QLabel()  # why Locate would refuse the axes or intrinsics
        self.refusal.setWordWrap(True)
        self.refusal.setStyleSheet("color: #b00000;")
        self.accuracy = number_box(0.05, 0.001, 5.0, 0.01, 3)
        self.accuracy.valueChanged.connect(lambda _: self._plan_position())
        self.plan_note = QtWidgets.QLabel()  # the shots the position seen needs
        self.plan_note.setWordWrap(True)
        self.seen = None  # the target seen last: its points, image size and readings
        self.position_plan = None  # `core.planning.position.PositionPlan` for it
        self.plan_worker = None
        self.shots_of: dict[str, int] = {}  # each position's shots captured

        self.simulated_target = QtWidgets.QGroupBox(self.tr("Simulated target"))
        target_row = QtWidgets.QHBoxLayout(self.simulated_target)
        for label, box in ((self.tr("distance (mm)"), self.distance),
                           (self.tr("azimuth"), self.azimuth),
                           (self.tr("elevation"), self.elevation)):
            target_row.addWidget(QtWidgets.QLabel(label))
            target_row.addWidget(box)
        target_row.addWidget(place)
        self.simulated_target.setVisible(self.twin)
        self.board = QtWidgets.QGroupBox(self.tr("Target (circle grid)"))
        self.target_row = TargetRow(self.rig.targets[TARGET].target)  # a starting point
        QtWidgets.QHBoxLayout(self.board).addWidget(self.target_row)
        self.board.setVisible(not self.twin)  # the twin's target is the twin's

        controls = QtWidgets.QFormLayout()
        aim = QtWidgets.QHBoxLayout()
        aim.addWidget(QtWidgets.QLabel(self.tr("pan (deg)")))
        aim.addWidget(self.pan)
        aim.addWidget(QtWidgets.QLabel(self.tr("tilt (deg)")))
        aim.addWidget(self.tilt)
        aim.addWidget(self.turn_button)
        aim.addWidget(self.stop_button)
        controls.addRow(self.tr("Turntable"), aim)
        jog = QtWidgets.QHBoxLayout()
        jog.addWidget(self.jog_step)
        for button in self.jog_buttons.values():
            jog.addWidget(button)
        jog.addStretch(1)
        controls.addRow(self.tr("Jog by"), jog)
        capture_row = QtWidgets.QHBoxLayout()
        capture_row.addWidget(self.position)
        capture_row.addWidget(self.capture_button)
        controls.addRow(self.tr("Position"), capture_row)
        controls.addRow(self.tr("Accuracy (mm, one sigma)"), self.accuracy)
        controls.addRow("", self.plan_note)
        side = QtWidgets.QVBoxLayout()
        side.addWidget(QtWidgets.QLabel(self.tr("Captured")))
        side.addWidget(self.captured)
        body = QtWidgets.QHBoxLayout()
        body.addWidget(self.view, 2)
        body.addLayout(side, 1)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.refusal)
        layout.addWidget(self.simulated_target)
        layout.addWidget(self.board)
        layout.addLayout(controls)
        layout.addLayout(body, 1)
        layout.addWidget(self.status)
        self.worker = None
        self._on_failure = None  # the running job's own reaction to a failure (`_run`)
        self.folder = None  # the session's image set, from its first capture
        self.frames = 0
        self.in_view = None  # whether the last image showed the whole target

    def target(self):
        """The target the camera looks for: the twin's, or the one described here."""

        if self.twin:
            return self.rig.targets[TARGET].target
        return self.target_row.target()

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

    def _busy(self, busy: bool) -> None:
        """One move at a time: the controls that start one are off while one runs."""
        for button in (self.turn_button, self.capture_button):
            button.setEnabled(not busy)
        for (name, _), button in self.jog_buttons.items():
            button.setEnabled(not busy and name in self.axes)

    def _run(self, make_job, done, failed=None) -> None:
        """Run the job off the UI thread: `done(result)` when it ends; when it fails or is
        stopped, `failed(sentence)` (if given), then the page's own report, in one slot:
        two slots of a signal from the job's thread are two events, and the page could
        show its report before the first had run."""
        self._busy(True)
        self._on_failure = failed
        self.worker = JobWorker(make_job)
        self.worker.signals.finished.connect(done)
        self.worker.signals.failed.connect(self._job_failed)
        self.pool.start(self.worker)

    def _job_failed(self, sentence: str) -> None:
        if self._on_failure is not None:
            self._on_failure(sentence)
        self._failed(sentence)

    def _look(self, goals) -> None:
        """Move the turntable (off the UI thread) to `goals(reading)`, a dict from pan and
        tilt to degrees given a function reading an axis, then take an image; the view
        shows it with the readings."""
        if self.camera is None:
            self.status.setText(self.tr("No camera: {reason}").format(reason=self._no_camera))
            return
        from core.errors import RotvisError, Stopped

        turntable, axes, camera = self.turntable, self.axes, self.camera
        self.in_view = None  # known once the image is looked at
        self.devices.allow_motion()  # the operator asked for this move
        stopped_at: dict[str, float] = {}  # the readings where a Stop left the axes

        def readings() -> dict[str, float]:
            return {n: turntable.position(axes[n]) if n in axes else 0.0
                    for n in ("pan", "tilt")}

        def job():
            yield Progress("turning", 0, 1)
            try:
                for name, value in goals(lambda n: turntable.position(axes[n])).items():
                    turntable.move_to(axes[name], value)
            except Stopped:
                with contextlib.suppress(RotvisError):  # no answer: the boxes stay as they are
                    stopped_at.update(readings())
                raise
            return camera.grab().image, readings()

        self.status.setText(self.tr("Turning…"))
        self._run(job, self._show, lambda _: self._read_back(stopped_at))

    def _read_back(self, readings: dict[str, float]) -> None:
        """The boxes at the axes' `readings` (deg; none when not read): a capture after a
        Stop takes the frame where the axes stopped, not where they were going."""
        if readings:
            self.pan.setValue(readings["pan"])
            self.tilt.setValue(readings["tilt"])

    def turn(self) -> None:
        """To the readings in the boxes."""
        goals = {"pan": self.pan.value()}
        if "tilt" in self.axes:
            goals["tilt"] = self.tilt.value()
        self._look(lambda _reading: goals)

    def jog(self, name: str, sign: int) -> None:
        """`name` (pan or tilt) by the chosen step, `sign` +1 or -1, from where it is."""
        step = sign * float(self.jog_step.currentData())
        self._look(lambda reading: {name: reading(name) + step})

    def _show(self, looked) -> None:
        from core.detection.depth import display_copy
        from core.detection.points import NotFound, detect_target
        from core.errors import InputError

        self._busy(False)
        image, readings = looked
        self.pan.setValue(readings["pan"])  # a capture takes it where it is now
        self.tilt.setValue(readings["tilt"])
        eight = np.ascontiguousarray(display_copy(image))
        shown = QtGui.QImage(eight.data, eight.shape[1], eight.shape[0], eight.strides[0],
                             QtGui.QImage.Format_Grayscale8).copy()
        self.in_view = False
        try:
            points, _, _ = detect_target(image, self.target())
            self.in_view = True
            self.seen = (points, (image.shape[1], image.shape[0]), readings["pan"],
                         readings["tilt"])
            self._plan_position()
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
        except InputError as exc:  # the target described is not one
            found = error_sentence(exc)
        self.view.setPixmap(QtGui.QPixmap.fromImage(shown).scaled(
            self.view.size(), QtCore.Qt.KeepAspectRatio, QtCore.Qt.SmoothTransformation))
        self.status.setText(self.tr("At pan {pan_deg:.2f}, tilt {tilt_deg:.2f} deg: "
                                    "{found}.").format(
            pan_deg=readings["pan"], tilt_deg=readings["tilt"], found=found))

    def _refused(self) -> str:
        """Why Locate would refuse calibration.yaml's axes or main camera's intrinsics
        now (stale, or missing: `core.pipeline.localize.check_inputs`), in the words of the
        rest of the application, naming the wizard that takes them again; "" when it
        would take them. Shown above the page, and in place of a capture."""
        from core.errors import RotvisError, StaleInput
        from core.pipeline.localize import check_inputs
        from core.project import Project

        try:
            check_inputs(Project(self.project).calibration())
        except StaleInput as exc:
            return stale_sentence(exc)
        except RotvisError as exc:
            return error_sentence(exc)
        return ""

    def capture(self) -> None:
        from core.acquisition.sequences import PlannedShot, Sequence, acquire
        from core.errors import InputError

        refused = self._refused()  # read again: another wizard may have taken them since
        self.refusal.setText(refused)
        if refused:
            self.status.setText(refused)
            return
        name = self.position.text().strip()
        if not name:
            self.status.setText(self.tr("Name the position first."))
            return
        if self.camera is None:
            self.status.setText(self.tr("No camera: {reason}").format(reason=self._no_camera))
            return
        try:
            target = self.target()
        except InputError as exc:
            self.status.setText(error_sentence(exc))
            return
        shot = PlannedShot(self.frames, "localize", TARGET, ("main",), self.pan.value(),
                           self.tilt.value(), name)
        sequence = Sequence(self.devices.sequence_turntable(),
                            {"main": self.devices.config.cameras["main"]}, {TARGET: target},
                            [shot], self.devices.settle_s)
        if self.folder is None:  # the session's set, new at its first capture
            from core.project import Project

            self.folder = Project(self.project).new_set("localize")
        folder = self.folder
        turntable, camera = self.turntable, self.camera
        simulated = self.devices.takes_simulated("main")
        pan, tilt = self.pan.value(), self.tilt.value()
        self._run(lambda: acquire(sequence, folder, turntable, {"main": camera},
                                  simulated=simulated), lambda _: self._captured(name, pan, tilt))

    def _plan_position(self) -> None:
        """The fewest shots of the position the camera sees (the target's points in the
        last image, at its readings) that reach the accuracy asked, predicted through
        the calibration so far (`core.planning.position`) off the UI thread; nothing
        where no target was seen or Locate would refuse the calibration."""
        from core.errors import RotvisError
        from core.planning.noises import (
            TWIN_CORNER_NOISE_PX,
            TYPICAL_CORNER_NOISE_PX,
            TYPICAL_READING_NOISE_DEG,
            Noises,
        )
        from core.planning.position import plan_position
        from core.project import Project

        self.position_plan = None
        if self.seen is None or self._refused():
            self.plan_note.setText("")
            return
        try:
            calibration = Project(self.project).calibration()
            target = self.target()
        except RotvisError as exc:
            self.plan_note.setText(error_sentence(exc))
            return
        noises = Noises.measured(calibration, TWIN_CORNER_NOISE_PX if self.twin
                                 else TYPICAL_CORNER_NOISE_PX, TYPICAL_READING_NOISE_DEG)
        points, size, pan, tilt = self.seen
        limit = self.accuracy.value()

        def job():
            yield Progress("planning", 0, 1)
            return plan_position(calibration, target, points, size, pan, tilt, limit, noises)

        self.plan_note.setText(self.tr("Planning the shots of this position…"))
        self.plan_worker = JobWorker(job)
        self.plan_worker.signals.finished.connect(self._position_planned)
        self.plan_worker.signals.failed.connect(self.plan_note.setText)
        self.pool.start(self.plan_worker)

    def _position_planned(self, plan) -> None:
        self.position_plan = plan
        self._show_position_plan()

    def _show_position_plan(self) -> None:
        """What the plan of the position seen says, with the shots of the position named
        that are captured."""
        from core.planning.position import PLANNED

        plan = self.position_plan
        if plan is None:
            return
        if not plan.met:
            part = plan.largest.part
            what = self.tr("this position's own shots") if getattr(
                part, "params", {}).get("position") == PLANNED else translated(part)
            self.plan_note.setText(self.tr(
                "Even {shots} shots give {sigma_mm:.3f} mm here: {share:.0f} % of its "
                "variance comes from {what}.").format(
                shots=plan.shots, sigma_mm=plan.written_at_most_mm,
                share=100 * plan.largest.fraction, what=what))
            return
        name = self.position.text().strip()
        taken = self.shots_of.get(name, 0)
        reach = self.tr("One shot of this position reaches") if plan.shots == 1 else \
            self.tr("{shots} shots of this position reach").format(shots=plan.shots)
        text = reach + " " + self.tr("{limit_mm:g} mm (σ {sigma_mm:.3f} mm, written at most "
                                     "{at_most_mm:.3f} mm 19 times in 20).").format(
            limit_mm=self.accuracy.value(), sigma_mm=plan.sigma_mm,
            at_most_mm=plan.written_at_most_mm)
        if taken >= plan.shots:
            text += " " + self.tr("{name} has {taken}: reached.").format(name=name, taken=taken)
        else:
            text += " " + self.tr("{name} has {taken} of them.").format(name=name, taken=taken)
        self.plan_note.setText(text)

    def _captured(self, name: str, pan: float, tilt: float) -> None:
        self._busy(False)
        self.shots_of[name] = self.shots_of.get(name, 0) + 1
        self._show_position_plan()
        self.frames += 1
        taken = self.tr("{name} at pan {pan_deg:.2f}, tilt {tilt_deg:.2f}").format(
            name=name, pan_deg=pan, tilt_deg=tilt)
        self.captured.addItem(taken)
        self.status.setText(taken)  # in place of what it said before (a refusal, say)
        self.completeChanged.emit()

    def _failed(self, sentence: str) -> None:
        self._busy(False)
        self.status.setText(sentence)
        self.wizard().log(self.tr("localization: {sentence}").format(sentence=sentence))

    def initializePage(self) -> None:
        from core.errors import RotvisError

        self.folder = None  # a new session: a new set at its first capture
        self.frames = 0
        self.captured.clear()
        self.shots_of, self.seen, self.position_plan = {}, None, None
        self.plan_note.setText("")
        self.refusal.setText(self._refused())
        try:
            self.camera = self.devices.camera("main", TARGET)
        except RotvisError as exc:  # the device's own words: one sentence
            self.camera, self._no_camera = None, error_sentence(exc)
            self.status.setText(self.tr("No camera: {reason}").format(reason=self._no_camera))

    def isComplete(self) -> bool:
        return self.frames > 0


class LocatePage(JobPage):
    def __init__(self, project: Path, pool):
        super().__init__(pool, self.tr("Locating"),
                         self.tr("Every position from its frames, through the calibrated "
                                 "axes."), self.tr("localization"))
        self.project = project

    def initializePage(self) -> None:
        from core.project import Project

        project, folder = Project(self.project), self.wizard().page(0).folder

        def job():
            from core.formats.imageset import load_imageset
            from core.pipeline.batch import run_batch

            batch = yield from run_batch(load_imageset(folder), project.calibration(),
                                         ["localize"], RUN_OPTIONS)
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
        self.comparison_note = QtWidgets.QLabel()  # why the comparison could not be made
        self.comparison_note.setWordWrap(True)
        self.comparison_note.setStyleSheet("color: #b00000;")
        for table in (self.table, self.comparison):
            table.horizontalHeader().setStretchLastSection(True)
            fit_rows(table)
        self.warnings = warnings_label()
        self.written = QtWidgets.QLabel()
        self.written.setWordWrap(True)
        # scrolled where the page is taller than the wizard: the view, never smaller than
        # plots.VIEW_MINIMUM_PX, and the tables as tall as their rows would otherwise be
        # squeezed over one another (the view covered the Compare button)
        content = QtWidgets.QWidget()
        layout = QtWidgets.QVBoxLayout(content)
        layout.addWidget(self.table)
        layout.addWidget(self.warnings)
        layout.addWidget(self.written)
        layout.addWidget(self.notice)
        layout.addLayout(self.view_holder, 3)
        layout.addWidget(reference, 0, QtCore.Qt.AlignLeft)
        layout.addWidget(self.comparison_note)
        layout.addWidget(self.comparison)
        scrolled = QtWidgets.QScrollArea()
        scrolled.setWidgetResizable(True)
        scrolled.setFrameShape(QtWidgets.QFrame.NoFrame)
        scrolled.setWidget(content)
        QtWidgets.QVBoxLayout(self).addWidget(scrolled)
        self.positions: dict = {}
        self.located = None
        self.view = None

    def initializePage(self) -> None:
        from core.calibration.document import Calibration
        from core.pipeline.localize import summarize
        from core.project import Project

        batch = self.wizard().page(1).result
        show_warnings(self.warnings, batch.warnings, self.wizard().log)
        located = batch.steps["localize"].section("localization")
        [shown] = summarize(Calibration().with_results([located]), None)
        self.located = located
        self.positions = located.positions
        self.table.setRowCount(len(self.positions))
        for row, (name, p) in enumerate(self.positions.items()):
            xyz = shown.figure(f"localization.{name}")
            for column, text in enumerate([name, *(f"{v:.2f}" for v in p.xyz_mm),
                                           xyz.text.rsplit("± ", 1)[-1], str(p.frames)]):
                self.table.setItem(row, column, QtWidgets.QTableWidgetItem(text))
        fit_rows(self.table)
        self._draw(np.array([p.xyz_mm for p in self.positions.values()]))
        self.wizard().log(self.tr("localization: {count} position(s)").format(
            count=len(self.positions)))
        commit_results(self.wizard(), Project(self.project), batch.sections, self.written,
                       "localization")

    def _draw(self, xyz: np.ndarray) -> None:
        """The positions `xyz` (main frame, mm) with the turntable's axes of the project's
        calibration, which located them."""
        from core.project import Project

        if self.view is not None:
            self.view.setParent(None)
        self.view = _positions_view(list(self.positions), xyz, self.notice,
                                    Project(self.project).calibration().turntable)
        self.view_holder.addWidget(self.view)

    def _choose_reference(self) -> None:
        path, _ = QtWidgets.QFileDialog.getOpenFileName(self, self.tr("Reference distances"),
                                                        str(self.project),
                                                        self.tr("CSV (*.csv)"))
        if path:
            self.compare(path)

    def compare(self, path: str) -> None:
        from core.errors import InputError
        from core.formats.positions import read_reference_distances, reference_comparison

        try:
            rows = reference_comparison(self.located, read_reference_distances(path))
        except InputError as exc:  # said until a comparison is made
            self.comparison_note.setText(error_sentence(exc))
            self.comparison.setRowCount(0)
            fit_rows(self.comparison)
            return
        self.comparison_note.clear()
        self.comparison.setRowCount(len(rows))
        for k, r in enumerate(rows):
            for column, text in enumerate([r.start, r.end, f"{r.reference_mm:.3f}",
                                           f"{r.measured_mm:.3f}",
                                           f"{r.error_mm:+.3f} ± {r.std_mm:.3f}"]):
                self.comparison.setItem(k, column, QtWidgets.QTableWidgetItem(text))
        fit_rows(self.comparison)


def _positions_view(names: list[str], xyz: np.ndarray, notice: QtWidgets.QLabel,
                    turntable=None) -> QtWidgets.QWidget:
    """The positions around the rig (main frame, mm), named, the main camera at pan =
    tilt = 0 (the frame's origin, looking along +z) and the turntable's axes they were
    located with (`turntable`, a `TurntableSection` in frame main): 3D with OpenGL, else
    from above."""
    translate = QtCore.QCoreApplication.translate
    if opengl_available():
        from core.geometry.kinematics import Pose

        view = view_3d("main")
        view.add_camera("main", Pose.identity(), plots.MAIN_CAMERA)
        if turntable is not None and turntable.frame == "main":
            tilt = turntable.axes.tilt
            view.add_turntable_axes(turntable.axes.pan.axis,
                                    None if tilt is None else tilt.axis)
        view.add_points(names, xyz, plots.POSITION)
        notice.setText("")
        return view
    plot = pyqtgraph.PlotWidget()
    plot.setAspectLocked(True)
    plot.addLegend()
    plots.label_axes(plot, translate("PositionsPage", "x (mm)"),
                     translate("PositionsPage", "z (mm), forward"))
    plot.plot(xyz[:, 0], xyz[:, 2], pen=None, symbol="o", symbolBrush="#c0392b",
              name=translate("PositionsPage", "positions"))
    plots.name_points(plot, names, xyz[:, 0], xyz[:, 2], "#c0392b")
    plot.plot([0], [0], pen=None, symbol="s", symbolBrush="#4a7bb7",
              name=translate("PositionsPage", "main camera"))
    if turntable is not None and turntable.frame == "main":
        tilt = turntable.axes.tilt
        plots.turntable_axes_from_above(plot, turntable.axes.pan.axis,
                                        None if tilt is None else tilt.axis,
                                        translate("PositionsPage", "pan axis"),
                                        translate("PositionsPage", "tilt axis"))
    notice.setText(translate(
        "PositionsPage", "No OpenGL on this display: the positions are shown from above "
        "(x, z) instead of in 3D."))
    return plot


class LocalizeWizard(RigWizard):
    """On the rig's `devices` (`devices.rig_devices.RigDevices`)."""

    def __init__(self, project: Path, pool, devices, log, parent=None):
        super().__init__(log, devices, parent)
        self.setWindowTitle(self.tr("Omnidirectional localization"))
        self.addPage(CapturePage(project, pool, devices))
        self.addPage(LocatePage(project, pool))
        self.addPage(PositionsPage(project))
        self.resize(900, 720)
        offer_export(self, project)
