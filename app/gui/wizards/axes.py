"""The auxiliary-cameras-and-axes wizard (seed 001): the image set of the procedure,
taken on the rig's turntable with the rig's cameras (rig shots, the register shots, pan
and tilt sweeps; the four auxiliary cameras' views side by side as they come), or
rendered whole by the simulated rig (intrinsics frames of every camera too), or a saved
set; the rig and the axes fitted, and a view of the cameras, the board's circles and
the axes around the rig (3D, or from above without OpenGL) with the diagnostics an
operator acts on.

On the turntable the procedure is `core.acquisition.sequences.axes_procedure`, taken by
`core.acquisition.sequences.acquire_per_target` (the twin's cameras render one target
each: the turntable's board, or the reference board for the register shots) into a new
set of the project's, then `core.pipeline.batch.run_batch(..., ["rig", "axes"])` on the
cameras' intrinsics in the project's calibration.yaml (the intrinsics wizard writes
them, one camera at a time); the other sources run `run_batch(..., ["intrinsics",
"rig", "axes"])`, as `rotvis batch` does. The results go into calibration.yaml through
`core.project.Project.commit`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.gui import plots
from app.gui.i18n import error_sentence, translated
from app.gui.operator_prompt import OperatorPrompt
from app.gui.qt import QtCore, QtWidgets, opengl_available, pyqtgraph
from app.gui.widgets import (
    CameraViews,
    TargetRow,
    chosen_path,
    commit_results,
    offer_export,
    show_warnings,
    view_3d,
    warnings_label,
)
from app.gui.wizards.base import RigWizard
from app.gui.wizards.job_page import JobPage
from app.gui.worker import JobWorker
from core.acquisition.sequences import REGISTER_SHOTS
from core.jobs import ACQUIRING, Progress, share
from core.pipeline.context import RunOptions
from core.twin.rig import REGISTER_PLACES
from core.twin.scenarios import SimulationOptions

SOURCE, FIT, RESULTS = range(3)
AXES_REQUIREMENT_DEG = 0.002  # the planner's requirement to begin with: seed 001's shots
# reach it on the twin (0.0011 deg predicted, the tilt axis's)
RUN_OPTIONS = RunOptions(by="the axes wizard")
MAIN = "main"
AUX = ("aux1", "aux2", "aux3", "aux4")
BOARD, REFERENCE = "board", "ref"  # on the turntable; static, for the register shots


class SourcePage(QtWidgets.QWizardPage):
    """Where the images come from: the simulated rig's whole scenario, the rig's
    turntable and cameras, or a saved set."""

    def __init__(self, project: Path, devices, pool):
        super().__init__()
        self.project, self.devices, self.pool = project, devices, pool
        self.setTitle(self.tr("The images"))
        self.setSubTitle(self.tr("Seed 001's procedure: rig and register shots, pan and tilt "
                                 "sweeps of the board on the turntable, seen by the "
                                 "auxiliary cameras."))
        self.simulated = QtWidgets.QRadioButton(self.tr("Take them on the simulated rig "
                                                        "(about 200 images, a minute)"))
        self.turntable = QtWidgets.QRadioButton(self.tr(
            "Take them on the rig's turntable (rig shots, register shots, sweeps)"))
        self.saved = QtWidgets.QRadioButton(self.tr("A saved image set:"))
        # the twin's whole scenario on the simulated rig, the real turntable otherwise
        (self.simulated if devices.simulated else self.turntable).setChecked(True)
        self.path = QtWidgets.QLineEdit()
        self.path.setPlaceholderText(self.tr("imageset.yaml or the folder holding it"))
        self.path.textChanged.connect(self.completeChanged)
        for button in (self.simulated, self.turntable, self.saved):
            button.toggled.connect(self.completeChanged)
        self.turntable.toggled.connect(lambda _: self.check_turntable())

        self.board, self.reference = TargetRow(), TargetRow()
        self.twin = any(devices.is_twin(name) for name in (MAIN, *AUX))
        if self.twin:  # the twin renders its own boards: described as they are
            for row, name in ((self.board, BOARD), (self.reference, REFERENCE)):
                row.show_target(devices.rig.targets[name].target, editable=False)
        self.boards = QtWidgets.QWidget()
        form = QtWidgets.QFormLayout(self.boards)
        form.setContentsMargins(24, 0, 0, 0)
        form.addRow(self.tr("Board on the turntable (grid, spacing mm)"), self.board)
        form.addRow(self.tr("Reference board of the register shots"), self.reference)
        self.register_shots = QtWidgets.QSpinBox()
        self.register_shots.setRange(1, len(REGISTER_PLACES))
        self.register_shots.setValue(REGISTER_SHOTS)
        self.register_shots.setToolTip(self.tr(
            "Before each register shot the reference board goes to another place, wholly in "
            "view of main and aux1, at another distance and tilt (on the simulated rig it "
            "moves itself): one shot leaves the axes in the main camera's frame several times "
            "less sure."))
        form.addRow(self.tr("Register shots (the board moved between them)"),
                    self.register_shots)
        self.requirement = QtWidgets.QDoubleSpinBox()
        self.requirement.setDecimals(4)
        self.requirement.setRange(0.0001, 1.0)
        self.requirement.setSingleStep(0.0005)
        self.requirement.setValue(AXES_REQUIREMENT_DEG)
        self.requirement.setSuffix(" °")
        self.plan_button = QtWidgets.QPushButton(self.tr("Plan the shots"))
        self.plan_button.setToolTip(self.tr(
            "Predicts the σ of the axes before any image, from the joint adjustment and the "
            "calibration so far, and chooses the fewest shots that reach it"))
        self.plan_button.clicked.connect(self.plan)
        self.plan_note = QtWidgets.QLabel()
        self.plan_note.setWordWrap(True)
        self.planning = QtWidgets.QWidget()
        plan_row = QtWidgets.QHBoxLayout(self.planning)
        plan_row.setContentsMargins(0, 0, 0, 0)
        plan_row.addWidget(QtWidgets.QLabel(self.tr("The axes' directions to")))
        plan_row.addWidget(self.requirement)
        plan_row.addWidget(self.plan_button)
        plan_row.addStretch(1)
        self.note = QtWidgets.QLabel()
        self.note.setWordWrap(True)
        self.note.setStyleSheet("color: #b00000;")

        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.simulated)
        layout.addWidget(self.turntable)
        layout.addWidget(self.boards)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.saved)
        row.addWidget(self.path, 1)
        layout.addLayout(row)
        layout.addWidget(self.planning)
        layout.addWidget(self.plan_note)
        layout.addWidget(self.note)
        layout.addStretch(1)
        self.plan_worker, self.planning_now = None, False
        self.choices = None  # the plan's shots, once planned (core.twin.scenarios.PlanChoices)
        self.saved.toggled.connect(lambda on: self.planning.setDisabled(on))
        self.simulated.toggled.connect(self._source_changed)
        self.check_turntable()

    def _source_changed(self) -> None:
        """A plan made for the other source (the simulated rig's whole scenario, or the
        turntable's procedure) is dropped, and said so."""
        if self.choices is None:
            return
        self.choices = None
        self.wizard().procedure = {}
        self.register_shots.setValue(REGISTER_SHOTS)
        self.plan_note.setText(self.tr("The plan was made for the other source: seed 001's "
                                       "shots again; plan again for this one."))

    def plan(self) -> None:
        """The fewest shots whose axes reach the requirement (`core.planning.search`),
        predicted on the rig's description with the calibration so far (its intrinsics
        given, and the noises it measured; where it measured none, the twin's or typical
        ones): on the simulated rig's whole scenario, or on the turntable's procedure.
        Worked out off the UI thread (a few predictions of a second each); the plan
        then sets the procedure's shots and says what it predicts, or says in one
        sentence what limits a requirement no plan reaches."""
        from core.calibration.document import Calibration
        from core.errors import Cancelled, RotvisError
        from core.planning.noises import (
            TWIN_CORNER_NOISE_PX,
            TYPICAL_CORNER_NOISE_PX,
            TYPICAL_READING_NOISE_DEG,
            Noises,
        )
        from core.planning.scenario import predict_scenario
        from core.planning.search import Unreachable, search
        from core.project import Project

        try:
            calibration = Project(self.project).calibration()
        except RotvisError as exc:
            self.plan_note.setText(error_sentence(exc))
            return
        on_turntable, devices = self.turntable.isChecked(), self.devices
        scenario = "axes" if on_turntable else "rig-and-axes"
        so_far = Calibration().with_results(list(calibration.cameras.values()))
        noises = Noises.measured(calibration, TWIN_CORNER_NOISE_PX if devices.simulated
                                 else TYPICAL_CORNER_NOISE_PX,
                                 devices.rig.turntable.reading_noise_deg if devices.simulated
                                 else TYPICAL_READING_NOISE_DEG)
        requirement, rig = self.requirement.value(), devices.rig_as_it_stands()

        def job():
            yield Progress("planning", 0, 1)

            def predict_for(choices):
                if self.plan_worker is not None and self.plan_worker.cancelled:
                    raise Cancelled()
                return predict_scenario(scenario, 0, rig, choices, noises, so_far).prediction

            try:
                return search(predict_for, {"axes_deg": requirement})
            except Unreachable as exc:
                return exc.judgement

        self.plan_button.setEnabled(False)
        self.planning_now = True
        self.plan_note.setText(self.tr("Planning…"))
        self.plan_worker = JobWorker(job)
        self.plan_worker.signals.finished.connect(self._planned)
        self.plan_worker.signals.failed.connect(self._not_planned)
        self.pool.start(self.plan_worker)
        self.completeChanged.emit()  # no Next while the plan may still change the shots

    def _not_planned(self, sentence: str) -> None:
        self.plan_button.setEnabled(True)
        self.planning_now = False
        self.plan_note.setText(sentence)
        self.completeChanged.emit()

    def _planned(self, planned) -> None:
        from core.planning.search import Searched

        self.plan_button.setEnabled(True)
        self.planning_now = False
        self.completeChanged.emit()
        if not isinstance(planned, Searched):
            self.plan_note.setText(self.tr(
                "No plan reaches {limit:g}° with these boards, cameras and noises: the most "
                "shots give {predicted:.4f}° ({figure}), limited most by {part} ({share:.0f} % "
                "of its variance).").format(
                limit=planned.limit, predicted=planned.predicted,
                figure=self.axis_named(planned.worst), part=translated(planned.largest.part),
                share=100 * planned.largest.fraction))
            return
        choices, sigmas = planned.choices, planned.prediction.sigmas
        self.choices = choices
        self.register_shots.setValue(choices.register_places)
        self.wizard().procedure = {"rig_pan_deg": choices.rig_pans_deg(),
                                   "pan_sweep_deg": choices.pan_sweep_deg(),
                                   "tilt_sweep_deg": choices.tilt_sweep_deg()}
        [judgement] = planned.judgements
        positions = max(s.value for n, s in sigmas.items()
                        if n.startswith("axes.") and n.endswith("position_mm"))
        self.plan_note.setText(self.tr(
            "Planned: rig shots every {rig:g}° of pan, {register} register places, the pan "
            "sweep every {pan:g}°, the tilt sweep every {tilt:g}°{views}. Predicted: the "
            "axes' directions to {direction:.4f}° ({figure}; the calibration will write at "
            "most {at_most:.4f}°, 19 times in 20), their positions to {position:.3f} mm."
        ).format(
            rig=choices.rig_pan_step_deg, register=choices.register_places,
            pan=choices.pan_sweep_step_deg, tilt=choices.tilt_sweep_step_deg,
            views="" if self.turntable.isChecked() else self.tr(
                ", {views} intrinsics views a camera{own}").format(
                views=choices.intrinsics_views, own="".join(
                    f", {camera} {views}" for camera, views in choices.views_by_camera)),
            direction=judgement.predicted, figure=self.axis_named(judgement.worst),
            at_most=judgement.written_at_most, position=positions))

    def axis_named(self, figure: str) -> str:
        """The axis a figure of `core.planning.sigmas` is of, as the wizard names it."""
        tilt = ".tilt." in figure
        reference = figure.startswith("axes_in_reference.")
        if reference:
            return self.tr("the tilt axis in aux1") if tilt else self.tr("the pan axis in aux1")
        return self.tr("the tilt axis") if tilt else self.tr("the pan axis")

    def target(self, which: str):
        """The turntable's board (`BOARD`) or the reference board (`REFERENCE`): the twin's,
        or as described here."""
        if self.twin:
            return self.devices.rig.targets[which].target
        return (self.board if which == BOARD else self.reference).target(which)

    def turntable_problem(self) -> str | None:
        """Why the procedure cannot start on the turntable, in one sentence; None when it
        can (every camera configured, a tilt axis, every camera's intrinsics known)."""
        from core.errors import RotvisError
        from core.project import Project

        names = (MAIN, *AUX)
        absent = [name for name in names if name not in self.devices.config.cameras]
        if absent:
            return self.tr("The hardware configuration has no camera {cameras}: the axes "
                           "procedure needs main and aux1 to aux4 (Rig, Hardware…)."
                           ).format(cameras=", ".join(absent))
        if "tilt" not in self.devices.turntable_axes:
            return self.tr("The turntable has no tilt axis: the axes procedure sweeps pan "
                           "and tilt (Rig, Hardware…).")
        try:
            in_use = Project(self.project).calibration_file.in_use()
        except RotvisError as exc:
            return error_sentence(exc)
        missing = [name for name in names if name not in in_use.calibration.cameras]
        if not missing:
            return None
        file, cameras = in_use.path.name, ", ".join(missing)
        if self.devices.simulated:
            return self.tr("{file} has no intrinsics for {cameras}: calibrate each of them "
                           "first with the camera intrinsics wizard, or take the whole "
                           "procedure, intrinsics frames included, on the simulated rig (the "
                           "first choice).").format(file=file, cameras=cameras)
        return self.tr("{file} has no intrinsics for {cameras}: calibrate each of them first "
                       "with the camera intrinsics wizard.").format(file=file, cameras=cameras)

    def check_turntable(self) -> bool:
        """Say why the turntable cannot be used (when it is chosen); whether it can."""
        self.boards.setVisible(self.turntable.isChecked())
        problem = self.turntable_problem() if self.turntable.isChecked() else None
        self.note.setText(problem or "")
        return problem is None

    def initializePage(self) -> None:
        self.check_turntable()

    def validatePage(self) -> bool:
        """Nothing starts on the turntable while a camera's intrinsics are missing
        (calibration.yaml is read again: the intrinsics wizard may have written it)."""
        return self.check_turntable()

    def isComplete(self) -> bool:
        if self.planning_now:
            return False
        if self.saved.isChecked():
            return chosen_path(self.path.text()).exists()
        return True


class FitPage(JobPage):
    """The images taken (on the turntable: the four views as they come) and the fit."""

    def __init__(self, project: Path, pool, devices):
        super().__init__(pool, self.tr("Calibrating the rig and the axes"),
                         self.tr("Intrinsics, the rig (chained, then jointly), the "
                                 "registration, the axes (the circle fits and the joint "
                                 "fit)."), self.tr("axes"), rig=devices)
        self.project, self.devices = project, devices
        self.views = CameraViews(AUX)
        self.view_box = QtWidgets.QWidget()
        self.view_box.setLayout(self.views)
        self.layout().insertWidget(2, self.view_box)
        # the turntable's procedure and its set (kept: one stopped part way is completed)
        self.sequence = self.procedure_set = None
        # the operator moves the reference board between the register shots
        self.ask = OperatorPrompt(self, lambda: (self.worker is not None and self.worker.cancelled)
                                  or devices.motion_stopped)

    def initializePage(self) -> None:
        source = self.wizard().page(SOURCE)
        self.view_box.setVisible(source.turntable.isChecked())
        if source.turntable.isChecked():
            self._on_turntable(source)
            return
        self.setSubTitle(self.tr("Intrinsics, the rig (chained, then jointly), the "
                                 "registration, the axes (the circle fits and the joint "
                                 "fit)."))
        saved = None if source.simulated.isChecked() else chosen_path(source.path.text())
        project = self.project
        self.folder = None  # no frames of the rig's to count as kept
        # the simulated rig as it stands: its main camera where its stage put it
        rig = self.devices.rig_as_it_stands() if saved is None else None
        options = SimulationOptions() if source.choices is None else \
            SimulationOptions(choices=source.choices)  # the planner's shots, once planned

        log = self.wizard().log

        def job():
            from dataclasses import replace

            from core.formats.imageset import load_imageset
            from core.pipeline.batch import run_batch
            from core.project import Project
            from core.twin.scenarios import simulate

            manifest = saved
            if manifest is None:
                manifest = yield from share(simulate(
                    "rig-and-axes", Project(project).new_set("axes-simulated"),
                    options=options, rig=rig), 0.0, ACQUIRING)
            imageset = load_imageset(manifest)
            base = Project(project).calibration()
            missing = tuple(name for name in imageset.cameras if name not in base.cameras
                            or base.cameras[name].is_stale)
            if missing and len(missing) < len(imageset.cameras):  # the others kept
                log(self.tr("axes: the intrinsics of {cameras} are calibrated from the set's "
                            "own views; those in calibration.yaml are kept").format(
                    cameras=", ".join(missing)))
            steps = (["intrinsics"] if missing else []) + ["rig", "axes"]
            batch = yield from share(run_batch(imageset, base, steps, replace(
                RUN_OPTIONS, cameras=missing or None)), 0.0 if saved else ACQUIRING, 1.0)
            return imageset, batch

        self.start(job)

    def _on_turntable(self, source: SourcePage) -> None:
        """Seed 001's procedure on the rig's turntable and cameras, then the rig and the
        axes fitted on the cameras' intrinsics in calibration.yaml (`procedure`). A
        procedure stopped part way and started again unchanged takes only the shots it
        lacks."""
        from core.acquisition.sequences import acquire_per_target, place_request
        from core.errors import InputError

        self.setSubTitle(self.tr("The turntable turns, the cameras take the boards; then the "
                                 "rig (chained, then jointly), the registration and the axes "
                                 "on the cameras' intrinsics from calibration.yaml."))
        devices = self.devices
        try:
            sequence = self.procedure(source)
        except InputError as exc:
            self._stopped(error_sentence(exc))
            return
        from core.project import Project

        project = Project(self.project)
        if (sequence != self.sequence or self.result is not None
                or self.procedure_set is None):
            self.procedure_set = project.new_set("axes")  # else: the one stopped part way
        self.folder, self.sequence = self.procedure_set, sequence
        self.planned = sum(len(shot.cameras) for shot in sequence.shots)
        for name in AUX:
            self.views.show_image(name, None)
        folder = self.folder
        simulated = devices.takes_simulated(*sequence.cameras)

        def job():
            from core.formats.imageset import load_imageset
            from core.pipeline.batch import run_batch

            base = project.calibration()
            place = devices.cameras.placer(lambda shot: self.ask(place_request(shot, sequence)))
            manifest = yield from share(acquire_per_target(
                sequence, folder, devices.turntable, devices.camera, simulated, place),
                0.0, ACQUIRING)
            imageset = load_imageset(manifest)
            batch = yield from share(run_batch(imageset, base, ["rig", "axes"], RUN_OPTIONS),
                                     ACQUIRING, 1.0)
            return imageset, batch

        self.start(job)
        self.worker.signals.progress.connect(self._shot_taken)

    def procedure(self, source: SourcePage):
        """Seed 001's procedure on the rig's turntable as a sequence
        (`core.acquisition.sequences.axes_procedure`, the wizard's `procedure` options):
        a camera of the twin's takes only the shots at which it sees the board; an
        InputError says why there is none."""
        from core.acquisition.sequences import axes_procedure

        devices = self.devices
        options = {"register_shots": source.register_shots.value(), **self.wizard().procedure}
        return axes_procedure(devices.sequence_turntable(), source.target(BOARD),
                              source.target(REFERENCE), cameras=dict(devices.config.cameras),
                              settle_s=devices.settle_s, sees=devices.sees, **options)

    def _shot_taken(self, progress: Progress) -> None:
        """The auxiliary cameras' images of the shot just taken."""
        if progress.stage != "acquiring" or not 0 < progress.done <= len(self.sequence.shots):
            return
        shot = self.sequence.shots[progress.done - 1]
        for name in AUX:
            if name in shot.cameras:
                self.views.show_image(name, self.folder / shot.image(name))


class ResultsPage(QtWidgets.QWizardPage):
    def __init__(self, project: Path):
        super().__init__()
        self.project = project
        self.setTitle(self.tr("The rig and the axes"))
        # the images small, two by two beside the 3D view: the view keeps its height
        self.views = CameraViews(AUX, columns=2, picture_px=(130, 104))
        self.summary = QtWidgets.QLabel()
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        self.notice = QtWidgets.QLabel()
        self.holder = QtWidgets.QVBoxLayout()
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.notice)
        self.warnings = warnings_label()
        layout.addWidget(self.warnings)
        pictures = QtWidgets.QHBoxLayout()
        pictures.addLayout(self.views)
        pictures.addLayout(self.holder, 1)
        layout.addLayout(pictures, 1)
        self.written = QtWidgets.QLabel()
        self.written.setWordWrap(True)
        layout.addWidget(self.written)
        self.view = None

    def initializePage(self) -> None:
        from core.calibration.document import Calibration
        from core.pipeline.axes import summarize
        from core.project import Project

        imageset, batch = self.wizard().page(FIT).result
        self._thumbnails(imageset, batch)
        show_warnings(self.warnings, batch.warnings, self.wizard().log)
        computed = Calibration().with_results(batch.sections)
        table = computed.turntable
        [shown] = summarize(computed, None)

        def text(key: str) -> str:
            return shown.figure(f"turntable.{key}").text

        summary = self.tr(
            "Pan axis ± {pan_deg} and ± {pan_mm}, tilt axis ± {tilt_deg} and ± {tilt_mm} "
            "(in {frame}). Tilt is {skew_deg} from perpendicular to pan and misses it by "
            "{miss_mm}. The board points lie {pan_rms_mm} and {tilt_rms_mm} from their "
            "circles; the turntable's readings err by {noise_deg} (one sigma). {left_out} "
            "frame(s) left out as disagreeing.").format(
            pan_deg=text("pan.direction_std"), pan_mm=text("pan.point_std"),
            tilt_deg=text("tilt.direction_std"), tilt_mm=text("tilt.point_std"),
            frame=table.frame, skew_deg=text("skew"), miss_mm=text("miss"),
            pan_rms_mm=text("pan.circles_rms"), tilt_rms_mm=text("tilt.circles_rms"),
            noise_deg=text("reading_noise"), left_out=len(table.frames_left_out))
        detections = [d for step in ("rig", "axes") for d in batch.steps[step].detections]
        missed = sum(not d.found for d in detections)
        if missed:  # every camera takes every shot on the turntable: some see no board
            summary += " " + self.tr(
                "The board was not found in {missed} of the {images} images (a camera that "
                "did not see all of it); they were left out.").format(
                missed=missed, images=len(detections))
        self.summary.setText(summary)
        self.wizard().log(self.tr("axes: skew {skew_deg}, miss {miss_mm}").format(
            skew_deg=text("skew"), miss_mm=text("miss")))
        self._draw(computed)
        commit_results(self.wizard(), Project(self.project), batch.sections, self.written,
                       "axes")

    def _thumbnails(self, imageset, batch) -> None:
        """Each auxiliary camera's first pan-sweep image in which the board was found (its
        first, when it was found in none)."""
        found = {d.image for d in batch.steps["axes"].detections if d.found}
        for name in AUX:
            frames = imageset.frames_of("axis-pan", name)
            chosen = next((f for f in frames if f.image in found), frames[0] if frames else None)
            self.views.show_image(name, imageset.path_of(chosen.image) if chosen else None)

    def _draw(self, calibration) -> None:
        """The cameras (frustums, named), the axes, the circles the board's centre traces
        about them and the board at zero readings, in the axes' frame (main once
        registered, else the reference camera)."""
        from core.geometry.kinematics import Pose

        if self.view is not None:
            self.view.setParent(None)
        table = calibration.turntable
        registration = calibration.registration
        # the cameras' poses in the axes' frame (x_frame = R x_camera + t)
        reference_into = (registration.main.pose.inverse() if table.frame == "main"
                          and registration is not None else Pose.identity())
        poses = {"aux1": reference_into}
        if calibration.rig is not None:
            for name, placed in calibration.rig.cameras.items():
                poses[name] = placed.pose.then(reference_into)
        lines = {name: getattr(table.axes, name).axis for name in ("pan", "tilt")}
        if table.frame == "main":
            poses["main"] = Pose.identity()
        elif registration is not None:
            poses["main"] = registration.main.pose
        points = np.array([pose.t for pose in poses.values()])
        board = table.axes.board_centre_at_zero_mm
        circles = table.board_circles()  # in the axes' frame
        if opengl_available():
            view = view_3d(table.frame)
            for name, pose in poses.items():
                view.add_camera(name, pose, plots.MAIN_CAMERA if name == MAIN
                                else plots.AUX_CAMERA)
            view.add_turntable_axes(lines["pan"], lines["tilt"])
            for name, kind in (("pan", plots.PAN_PATH), ("tilt", plots.TILT_PATH)):
                view.add_path(circles[name], kind)
            if board is not None:
                view.add_points([self.tr("board")], [board], plots.BOARD)
            self.notice.setText("")
            self.view = view
        else:
            plot = pyqtgraph.PlotWidget()
            plot.setAspectLocked(True)
            plot.addLegend()
            plots.label_axes(plot, self.tr("x (mm), main camera at zero"),
                             self.tr("z (mm), forward"))
            plot.plot(points[:, 0], points[:, 2], pen=None, symbol="s",
                      symbolBrush="#4a7bb7", name=self.tr("cameras"))
            plots.name_points(plot, list(poses), points[:, 0], points[:, 2], "#4a7bb7")
            for name, colour in (("pan", "#c0392b"), ("tilt", "#27ae60")):
                plot.plot(circles[name][:, 0], circles[name][:, 2],
                          pen=pyqtgraph.mkPen(colour, width=1, style=QtCore.Qt.DashLine))
            plots.turntable_axes_from_above(plot, lines["pan"], lines["tilt"],
                                            self.tr("pan axis"), self.tr("tilt axis"))
            self.notice.setText(self.tr("No OpenGL on this display: the rig is shown from "
                                        "above (x, z) instead of in 3D."))
            self.view = plot
        self.holder.addWidget(self.view)


class AxesWizard(RigWizard):
    """On the rig's `devices` (`devices.rig_devices.RigDevices`)."""

    def __init__(self, project: Path, pool, devices, log, parent=None):
        super().__init__(log, devices, parent)
        self.setWindowTitle(self.tr("Auxiliary cameras and axes"))
        # keyword arguments of core.acquisition.sequences.axes_procedure (fewer angles, say); none:
        # seed 001's
        self.procedure: dict = {}
        self.setPage(SOURCE, SourcePage(project, devices, pool))
        self.setPage(FIT, FitPage(project, pool, devices))
        self.setPage(RESULTS, ResultsPage(project))
        self.resize(900, 720)
        offer_export(self, project)
