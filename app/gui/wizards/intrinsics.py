"""The camera-intrinsics wizard: capture views live (the rig's camera with the detected
board drawn over it, a coverage map, a hint where to hold the board next, capture by
button or automatically on a new pose held still), or take a saved image set, or let
the simulated rig render one; calibrate with progress and cancel; see every camera's
result with its uncertainties and the per-view errors (outliers marked), leave views
out and calibrate again, preview the undistorted images; write calibration.yaml.

The work is `core`'s: `core.procedures.capture_guide` for the guidance,
`core.pipeline.batch.run_batch(..., ["intrinsics"])` for the calibration, as `rotvis
intrinsics` does; every set taken goes into a new folder of the project's
(`core.project.Project.new_set`), and the results into calibration.yaml through
`core.project.Project.commit`. Intrinsics calibrated elsewhere (OpenCV, ROS, Kalibr, or
another rotvis calibration) are imported into calibration.yaml as `--calib` reads them
(`core.formats.given`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.gui.i18n import error_sentence
from app.gui.live_view import LiveView
from app.gui.plots import label_axes
from app.gui.qt import QtCore, QtWidgets, pyqtgraph
from app.gui.widgets import (
    TargetRow,
    ask_to_make_stale,
    chosen_path,
    commit_results,
    fit_rows,
    number_box,
    offer_export,
    show_warnings,
    warnings_label,
)
from app.gui.wizards.base import RigWizard
from app.gui.wizards.job_page import JobPage
from app.gui.worker import JobWorker

SOURCE, LIVE, RUN, RESULTS = range(4)
BOARD = "board"  # the rig's chessboard, as the twin renders it
MIN_VIEWS = 6  # fewer do not determine the standard model well

translate = QtCore.QCoreApplication.translate


def distortion_model_names() -> dict[str, str]:
    """The distortion models the wizard offers (those of `rotvis intrinsics --model`,
    `core.procedures.intrinsics.MODELS`), each as the operator reads it, the default
    first."""
    return {"standard": translate("Intrinsics", "Standard: k1, k2, p1, p2, k3"),
            "radtan": translate("Intrinsics", "Without k3: k1, k2, p1, p2 (what Kalibr's "
                                "radtan takes)"),
            "rational": translate("Intrinsics", "Rational: 8 coefficients (wide-angle "
                                  "lenses)")}


class SourcePage(QtWidgets.QWizardPage):
    """Where the views come from: a live camera of the rig, a saved image set, or a set
    the simulated rig renders."""

    def __init__(self, project: Path, pool: QtCore.QThreadPool, devices,
                 camera: str | None = None):
        super().__init__()
        self.project, self.pool, self.devices = project, pool, devices
        self.setTitle(self.tr("The images"))
        self.setSubTitle(self.tr("Hold a board before one of the rig's cameras, or take an "
                                 "image set with intrinsics frames (imageset.yaml)."))
        self.live = QtWidgets.QRadioButton(self.tr("Live, from the camera"))
        self.saved = QtWidgets.QRadioButton(self.tr("A saved image set"))
        self.live.setChecked(True)
        self.camera = QtWidgets.QComboBox()
        self.camera.addItems(list(devices.config.cameras))
        if camera is not None and camera in devices.config.cameras:
            self.camera.setCurrentText(camera)
        self.camera.currentTextChanged.connect(self._camera_chosen)
        self.board = TargetRow()
        self.board_note = QtWidgets.QLabel()
        self.board_note.setWordWrap(True)
        live_form = QtWidgets.QFormLayout()
        live_form.addRow(self.tr("Camera"), self.camera)
        live_form.addRow(self.tr("Target (grid of inner corners or dots)"), self.board)
        live_form.addRow(self.board_note)

        self.path = QtWidgets.QLineEdit()
        self.path.setPlaceholderText(self.tr("imageset.yaml or the folder holding it"))
        self.path.textChanged.connect(self.completeChanged)
        browse = QtWidgets.QPushButton(self.tr("Browse…"))
        browse.clicked.connect(self._browse)
        self.simulate_button = QtWidgets.QPushButton(self.tr("Render a set on the simulated rig"))
        self.simulate_button.clicked.connect(self._simulate)
        self.import_button = QtWidgets.QPushButton(self.tr("Import intrinsics from a file…"))
        self.import_button.setToolTip(self.tr(
            "Intrinsics (and the rig, where the file has it) calibrated elsewhere: an OpenCV "
            "FileStorage, a ROS camera_info, a Kalibr camchain or a rotvis calibration. A "
            "file that names no camera gives the camera chosen above."))
        self.import_button.clicked.connect(self._choose_import)
        self.model = QtWidgets.QComboBox()
        for model, name in distortion_model_names().items():
            self.model.addItem(name, model)
        self.model.setToolTip(self.tr(
            "The lens distortion to calibrate. A Kalibr camchain takes k1, k2, p1, p2 only: "
            "choose the model without k3 for intrinsics to export to Kalibr."))
        model_form = QtWidgets.QFormLayout()
        model_form.addRow(self.tr("Distortion model"), self.model)
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.path, 1)
        row.addWidget(browse)

        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.live)
        layout.addLayout(live_form)
        layout.addSpacing(12)
        layout.addWidget(self.saved)
        layout.addLayout(row)
        layout.addWidget(self.simulate_button, 0, QtCore.Qt.AlignLeft)
        layout.addSpacing(12)
        layout.addLayout(model_form)
        layout.addSpacing(12)
        layout.addWidget(self.import_button, 0, QtCore.Qt.AlignLeft)
        layout.addWidget(self.status)
        layout.addStretch(1)
        for button in (self.live, self.saved):
            button.toggled.connect(self.completeChanged)
        self.worker = None
        self._camera_chosen(self.camera.currentText())

    def _camera_chosen(self, name: str) -> None:
        twin = self.devices.config.cameras.get(name, {}).get("backend") == "twin"
        if twin:
            self.board.show_target(self.devices.rig.targets[BOARD].target, editable=False)
        else:
            self.board.show_target(self.board.target(), editable=True)
        self.board_note.setText(self.tr("The simulated operator holds the rig's chessboard.")
                                if twin else "")

    def target(self):
        return self.board.target()

    def _browse(self) -> None:
        folder = QtWidgets.QFileDialog.getExistingDirectory(
            self, self.tr("The image set's folder"), str(self.project))
        if folder:
            self.path.setText(folder)

    def _simulate(self) -> None:
        from core.project import Project
        from core.twin.scenarios import simulate

        folder = Project(self.project).new_set("intrinsics-simulated")
        self.saved.setChecked(True)
        self.simulate_button.setEnabled(False)
        self.status.setText(self.tr("The simulated rig is taking the images…"))
        self.worker = JobWorker(lambda: simulate("intrinsics", folder, rig=self.devices.rig))
        self.worker.signals.progress.connect(
            lambda progress: self.status.setText(self.tr("{stage}: {done} of {total}").format(
                stage=QtCore.QCoreApplication.translate("Progress", progress.stage),
                done=progress.done, total=progress.total)))
        self.worker.signals.finished.connect(self._simulated)
        self.worker.signals.failed.connect(self._failed)
        self.pool.start(self.worker)

    def _choose_import(self) -> None:
        path, _ = QtWidgets.QFileDialog.getOpenFileName(
            self, self.tr("Intrinsics calibrated elsewhere"), str(self.project),
            self.tr("Calibrations (*.yaml *.yml *.xml *.json);;All files (*)"))
        if path:
            self.import_file(path)

    def import_file(self, path: str) -> None:
        """Read the calibration at `path` (`core.formats.given`, as `--calib` reads one),
        check it against the rig's cameras (and the twin's image sizes), and write it
        into the project's calibration.yaml; a bad file is said in one line. What the import
        would mark stale (what was computed from the intrinsics it replaces) is asked
        first: No leaves calibration.yaml as it was."""
        from core.errors import RotvisError
        from core.formats.given import THE_RIG, check_cameras, read_given_calibration
        from core.project import Project

        path = str(chosen_path(path))
        sizes = {name: (self.devices.rig.cameras[name].model.image_size
                        if self.devices.is_twin(name) else None)
                 for name in self.devices.config.cameras}
        try:
            given = read_given_calibration(path, self.camera.currentText() or None)
            check_cameras(given, sizes, path, THE_RIG)
        except RotvisError as exc:
            said = self.tr("Not imported: {reason}").format(reason=error_sentence(exc))
            self.status.setText(said)
            self.wizard().log(said)
            return
        project, sections = Project(self.project), list(given.sections())
        if not ask_to_make_stale(self, project.calibration_file.staled_by_commit(sections)):
            said = self.tr("Not imported: calibration.yaml is left as it was.")
            self.status.setText(said)
            self.wizard().log(said)
            return
        commit_results(self.wizard(), project, sections, self.status, "intrinsics")

    def _simulated(self, manifest) -> None:
        self.simulate_button.setEnabled(True)
        self.status.setText(self.tr("Taken: {manifest} (simulated; every result from it says "
                                    "so).").format(manifest=manifest))
        self.path.setText(str(manifest))

    def _failed(self, sentence: str) -> None:
        self.simulate_button.setEnabled(True)
        self.status.setText(sentence)

    def isComplete(self) -> bool:
        if self.live.isChecked():
            return self.camera.count() > 0
        text = self.path.text().strip()
        return bool(text) and Path(text).exists()

    def nextId(self) -> int:
        return LIVE if self.live.isChecked() else RUN


class LivePage(QtWidgets.QWizardPage):
    """The live view, the coverage, the hint; views taken into an image set that is
    written whole after every view (an interruption loses nothing)."""

    def __init__(self, project: Path, devices):
        super().__init__()
        self.project, self.devices = project, devices
        self.setTitle(self.tr("Show the board to the camera"))
        self.setSubTitle(self.tr("Red cells: no view has reached them yet. Take a view with "
                                 "the button, or let automatic capture take each new pose "
                                 "held still."))
        self.view = LiveView()
        self.view.drawn.connect(self._frame)
        self.hint = QtWidgets.QLabel()
        self.hint.setWordWrap(True)
        self.hint.setStyleSheet("font-weight: bold;")
        self.capture_button = QtWidgets.QPushButton(self.tr("Take this view"))
        self.capture_button.clicked.connect(self.capture)
        self.automatic = QtWidgets.QCheckBox(self.tr("Take new poses automatically"))
        self.automatic.setChecked(True)
        self.taken = QtWidgets.QListWidget()
        self.taken.setMaximumWidth(220)
        remove = QtWidgets.QPushButton(self.tr("Remove the selected view"))
        remove.clicked.connect(self._remove)
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        self.requirement = number_box(100, 1, 100000, 10, 0)  # the focal lengths', ppm
        self.requirement.valueChanged.connect(lambda _: self._advise())
        self.budget_note = QtWidgets.QLabel()  # what the budget says of the views so far
        self.budget_note.setWordWrap(True)
        self.advice = None  # `core.planning.intrinsics_views.ViewAdvice` of the views now
        self.adviser = QtCore.QThreadPool()  # one at a time: the newest views' wins
        self.adviser.setMaxThreadCount(1)
        self._advising: list[JobWorker] = []
        side = QtWidgets.QVBoxLayout()
        side.addWidget(QtWidgets.QLabel(self.tr("Views taken")))
        side.addWidget(self.taken, 1)
        side.addWidget(remove)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.view, 1)
        row.addLayout(side)
        buttons = QtWidgets.QHBoxLayout()
        buttons.addWidget(self.capture_button)
        buttons.addWidget(self.automatic)
        buttons.addStretch(1)
        buttons.addWidget(QtWidgets.QLabel(self.tr("Focal lengths to (ppm, one sigma)")))
        buttons.addWidget(self.requirement)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addLayout(row, 1)
        layout.addWidget(self.hint)
        layout.addWidget(self.budget_note)
        layout.addLayout(buttons)
        layout.addWidget(self.status)
        self.guide = self.imageset = self.camera = None
        self._points = self._previous = None
        self._image = None
        self.writer = QtCore.QThreadPool()  # one thread: the writes land in order
        self.writer.setMaxThreadCount(1)
        self._writes: list[JobWorker] = []
        self._numbered = 0

    def initializePage(self) -> None:
        from core.procedures.capture_guide import CaptureGuide

        source = self.wizard().page(SOURCE)
        name, target = source.camera.currentText(), source.target()
        self.camera_name, self.target = name, target
        try:
            self.camera = self.devices.camera(name, BOARD, held_by_hand=True)
            size = self.camera.image_size()
        except Exception as exc:  # a device's own words: one sentence
            self.status.setText(error_sentence(exc))
            return
        self.imageset = None  # a new set of the project's at the first view taken
        self.guide = CaptureGuide(size, target.pattern_size)
        self._numbered, self._writes = 0, []
        self.taken.clear()
        self.advice = None
        self._show_guidance()
        self.view.start(self.camera, target, self.status.setText)

    def cleanupPage(self) -> None:
        self.view.stop()
        self.adviser.clear()

    def _frame(self, points) -> None:
        self._image = self.view.frame  # at the camera's depth: saved as it is
        self._previous, self._points = self._points, points
        from core.procedures.capture_guide import is_steady

        if (self.automatic.isChecked() and points is not None and self.guide is not None
                and is_steady(points, self._previous) and self.guide.is_new_pose(points)):
            self.capture()

    def capture(self) -> None:
        """Take the frame on screen (if the board is in it) into the image set."""
        from core.formats.imageset import Frame

        if self._points is None or self._image is None or self.guide is None:
            self.status.setText(self.tr("No board in view: nothing taken."))
            return
        if self.imageset is None:
            self.imageset = self._new_set()
        number = self._numbered
        self._numbered += 1
        image = f"img/intrinsics_{self.camera_name}_{number:04d}.png"
        self.imageset.frames.append(Frame(image, self.camera_name, BOARD, "intrinsics",
                                          shot=number))
        self._write((image, self._image))
        self.guide.add(self._points)
        self.taken.addItem(Path(image).name)
        self._previous = None  # the next capture needs the board held still again
        self._show_guidance()
        self.completeChanged.emit()

    def _new_set(self):
        """The image set this capture goes into: a new folder of the project's, marked
        simulated when the twin's camera takes it or the twin's turntable holds it."""
        from core.formats.imageset import CameraEntry, ImageSet
        from core.project import Project

        folder = Project(self.project).new_set(f"intrinsics-{self.camera_name}")
        imageset = ImageSet(folder, {BOARD: self.target}, {self.camera_name: CameraEntry()})
        if self.devices.takes_simulated(self.camera_name):
            imageset.extra["simulated"] = {"acquired": "from the digital twin"}
        return imageset

    def _remove(self) -> None:
        row = self.taken.currentRow()
        if row < 0:
            return
        self.taken.takeItem(row)
        del self.imageset.frames[row]
        self.guide.remove(row)
        self._write()
        self._show_guidance()
        self.completeChanged.emit()

    def _write(self, png: tuple[str, np.ndarray] | None = None) -> None:
        """The image set as it stands now (and a new view's PNG first) written off the UI
        thread, in order: a PNG of 1.3 megapixels takes some 100 ms to write."""
        from dataclasses import replace

        from core.files import write_png
        from core.jobs import Progress

        snapshot = replace(self.imageset, frames=list(self.imageset.frames))

        def job():
            yield Progress("writing", 0, 1)
            if png is not None:
                (snapshot.folder / "img").mkdir(parents=True, exist_ok=True)
                write_png(snapshot.path_of(png[0]), png[1])
            return snapshot.save()

        worker = JobWorker(job)
        worker.signals.failed.connect(self.status.setText)
        self._writes.append(worker)  # kept until its signals are handled
        self.writer.start(worker)
        self.manifest = snapshot.folder / "imageset.yaml"

    def _show_guidance(self) -> None:
        coverage = self.guide.coverage()
        self.view.show_coverage(coverage.counts, self.guide.image_size)
        self.hint.setText(hint_text(self.guide.hint()))
        self._advise()
        if self.imageset is None:
            self.status.setText(self.tr("No view taken yet."))
            return
        self.status.setText(self.tr("{views} views; {covered:.0f} % of the image covered; "
                                    "written to {folder}").format(
            views=len(self.guide.views), covered=100 * coverage.covered_fraction,
            folder=self.imageset.folder))

    def _advise(self) -> None:
        """What the budget of the focal lengths says of the views so far, worked out off
        the UI thread (`core.planning.intrinsics_views.advise`, a second or two): their
        σ against the requirement, and the next view to take where they fall short."""
        from core.jobs import Progress
        from core.planning.intrinsics_views import LEAST_VIEWS, advise

        if self.guide is None:
            return
        views = list(self.guide.views)
        if len(views) < LEAST_VIEWS:
            self.budget_note.setText(self.tr(
                "From {count} views on, the focal lengths' σ is predicted here, and the view "
                "that lowers it most is asked for.").format(count=LEAST_VIEWS))
            return
        camera, target, size = self.camera_name, self.target, self.guide.image_size
        limit = self.requirement.value()

        def job():
            yield Progress("planning", 0, 1)
            return advise(camera, target, views, size, limit)

        worker = JobWorker(job)
        worker.signals.finished.connect(self._advised)
        worker.signals.failed.connect(self.budget_note.setText)
        self._advising.append(worker)  # kept until its signals are handled
        self.adviser.clear()  # an advice still waiting is of fewer views: this one instead
        self.adviser.start(worker)

    def _advised(self, advice) -> None:
        """The advice, where it is of the views taken now (another view taken or removed
        since: the newer advice follows)."""
        if self.guide is None or advice.views != len(self.guide.views):
            return
        self.advice = advice
        if advice.met:
            self.budget_note.setText(self.tr(
                "The focal lengths to ±{ppm:.0f} ppm (as the calibration will write them at "
                "most, 19 times in 20): the {limit:g} ppm asked is met.").format(
                ppm=advice.written_ppm, limit=advice.limit_ppm))
            return
        where = region_words()[advice.next_region]
        if advice.next_tilt:
            where = self.tr("{region}, {tilt}").format(region=where,
                                                      tilt=tilt_words()[advice.next_tilt])
        self.budget_note.setText(self.tr(
            "The focal lengths to ±{ppm:.0f} ppm, {limit:g} asked. The view that lowers it "
            "most: the board at the {where} (with it ±{next_ppm:.0f} ppm).").format(
            ppm=advice.written_ppm, limit=advice.limit_ppm, where=where,
            next_ppm=advice.next_ppm))

    def isComplete(self) -> bool:
        return self.guide is not None and len(self.guide.views) >= MIN_VIEWS

    def nextId(self) -> int:
        return RUN

    def validatePage(self) -> bool:
        self.view.stop()
        self.adviser.clear()
        self.writer.waitForDone()  # the set complete on disk before it is calibrated
        return True


def region_words() -> dict[str, str]:
    """The image's regions (`core.procedures.capture_guide.REGIONS`) in the operator's
    language."""
    translate = QtCore.QCoreApplication.translate
    return {"top left": translate("Hint", "top left"), "top": translate("Hint", "top"),
            "top right": translate("Hint", "top right"), "left": translate("Hint", "left"),
            "centre": translate("Hint", "centre"), "right": translate("Hint", "right"),
            "bottom left": translate("Hint", "bottom left"),
            "bottom": translate("Hint", "bottom"),
            "bottom right": translate("Hint", "bottom right")}


def tilt_words() -> dict[str, str]:
    """The board's tilts (`core.procedures.capture_guide.TILTS`) in the operator's
    language."""
    translate = QtCore.QCoreApplication.translate
    return {"left": translate("Hint", "turn the board's left edge away from the camera"),
            "right": translate("Hint", "turn the board's right edge away from the camera"),
            "up": translate("Hint", "tip the board's top edge away from the camera"),
            "down": translate("Hint", "tip the board's bottom edge away from the camera")}


def hint_text(hint) -> str:
    """A `core.procedures.capture_guide.Hint` in the operator's language."""
    translate = QtCore.QCoreApplication.translate
    regions, tilts = region_words(), tilt_words()
    if hint.kind == "region":
        return translate("Hint", "Hold the board so that it reaches the {region} of the "
                         "image.").format(region=regions[hint.detail])
    if hint.kind == "tilt":
        return translate("Hint", "The image is covered; now {tilt} (30 to 40 degrees)."
                         ).format(tilt=tilts[hint.detail])
    if hint.kind == "more":
        return translate("Hint", "Good coverage and tilts; take {count} more at varied places "
                         "and angles.").format(count=hint.detail)
    return translate("Hint", "Enough views: go on to calibrate.")


class RunPage(JobPage):
    """The calibration running."""

    def __init__(self, pool: QtCore.QThreadPool):
        translate = QtCore.QCoreApplication.translate
        super().__init__(pool, translate("RunPage", "Calibrating"), translate(
            "RunPage", "Detecting the target in every image, then Zhang's method with "
            "outlier rejection."), "intrinsics")

    def initializePage(self) -> None:
        self.start(_calibration(self.wizard().manifest(), self.wizard().distortion_model(),
                                ()))


def _calibration(manifest, model: str, left_out: tuple[str, ...]):
    """The job that calibrates the set's intrinsics frames with the distortion `model`
    (of `core.procedures.intrinsics.MODELS`), leaving out `left_out`."""
    from core.formats.imageset import load_imageset
    from core.pipeline.batch import run_batch
    from core.pipeline.context import RunOptions
    from core.procedures.intrinsics import IntrinsicsOptions

    options = RunOptions(intrinsics=IntrinsicsOptions(model=model, left_out=left_out),
                         by="the intrinsics wizard")

    def job():
        imageset = load_imageset(manifest)
        report = yield from run_batch(imageset, None, ["intrinsics"], options)
        return imageset, report

    return job


class ResultsPage(QtWidgets.QWizardPage):
    """Each camera's intrinsics with their one-sigma, the per-view errors (views can be
    left out and the camera calibrated again), the undistortion preview, and the file."""

    def __init__(self, project: Path, pool: QtCore.QThreadPool):
        super().__init__()
        self.project, self.pool = project, pool
        self.setTitle(self.tr("Results"))
        self.table = QtWidgets.QTableWidget(0, 7)
        self.table.setHorizontalHeaderLabels([self.tr("camera"), "fx", "fy", "cx", "cy",
                                              self.tr("RMS"), self.tr("views")])
        self.table.horizontalHeader().setStretchLastSection(True)
        self.table.verticalHeader().setVisible(False)
        self.plot = pyqtgraph.PlotWidget()
        self.plot.setMinimumHeight(120)
        label_axes(self.plot, self.tr("view"), self.tr("RMS error (px)"))
        self.views = QtWidgets.QListWidget()
        self.views.currentRowChanged.connect(self._preview)
        self.again = QtWidgets.QPushButton(self.tr("Leave the ticked views out and calibrate "
                                                   "again"))
        self.again.clicked.connect(self._calibrate_again)
        self.undistorted = QtWidgets.QCheckBox(self.tr("Undistorted"))
        self.undistorted.setChecked(True)
        self.undistorted.toggled.connect(lambda _: self._preview(self.views.currentRow()))
        self.preview = pyqtgraph.GraphicsLayoutWidget()
        self.preview_box = self.preview.addViewBox(lockAspect=True, invertY=True,
                                                   enableMouse=False)
        self.preview_image = pyqtgraph.ImageItem(levels=(0, 255))
        self.preview_box.addItem(self.preview_image)
        self.written = QtWidgets.QLabel()
        self.written.setWordWrap(True)

        self.preview.setMinimumSize(360, 280)
        left = QtWidgets.QVBoxLayout()
        left.addWidget(QtWidgets.QLabel(self.tr("Per-view error of the first camera (red: "
                                                "rejected as outliers)")))
        left.addWidget(self.plot, 1)
        left.addWidget(QtWidgets.QLabel(self.tr("Views (tick to leave out; red: rejected "
                                                "as outliers)")))
        left.addWidget(self.views, 1)
        left.addWidget(self.again)
        right = QtWidgets.QVBoxLayout()
        right.addWidget(self.undistorted)
        right.addWidget(self.preview, 1)
        lower = QtWidgets.QHBoxLayout()
        lower.addLayout(left, 1)
        lower.addLayout(right, 1)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.table)
        layout.addLayout(lower, 1)
        layout.addWidget(self.written)
        self.warnings = warnings_label()
        layout.addWidget(self.warnings)
        self.imageset = self.batch = self.worker = None

    def initializePage(self) -> None:
        self.show_result(*self.wizard().page(RUN).result)

    def show_result(self, imageset, batch) -> None:
        from core.pipeline.intrinsics import camera_summary
        from core.project import Project

        self.imageset, self.batch = imageset, batch
        results = batch.steps["intrinsics"].sections
        self.table.setRowCount(len(results))
        self.plot.clear()
        self.views.clear()
        for row, camera in enumerate(results):
            summary = camera_summary(camera, None)
            cells = [camera.name] + [summary.figure(f"{summary.key}.{key}").text
                                     for key in ("fx", "fy", "cx", "cy", "rms", "views")]
            for column, text in enumerate(cells):
                self.table.setItem(row, column, QtWidgets.QTableWidgetItem(text))
            if row == 0:
                self._show_views(camera)
        self.table.resizeColumnsToContents()
        fit_rows(self.table)
        commit_results(self.wizard(), Project(self.project), batch.sections, self.written,
                       "intrinsics")
        if imageset.simulated:
            self.written.setText(self.written.text() + self.tr(" (from simulated images)"))
        show_warnings(self.warnings, batch.warnings, self.wizard().log)

    def _show_views(self, result) -> None:
        """A camera's views (`core.calibration.cameras.CameraIntrinsics`): their RMS, the
        rejected in red, those left out listed to tick back in."""
        kept = list(result.per_view_rms_px.values())
        rejected = list(result.rejected_views.values())
        self.plot.addItem(pyqtgraph.BarGraphItem(x=list(range(len(kept))), height=kept,
                                                 width=0.7, brush="#4a7bb7"))
        if rejected:
            self.plot.addItem(pyqtgraph.BarGraphItem(
                x=list(range(len(kept), len(kept) + len(rejected))), height=rejected,
                width=0.7, brush="#c0392b"))
        self.camera = result.model
        rows = ([(image, rms, False) for image, rms in result.per_view_rms_px.items()]
                + [(image, rms, True) for image, rms in result.rejected_views.items()]
                + [(image, None, False) for image in result.left_out_views])
        for image, rms, outlier in rows:
            text = (f"{Path(image).name}  {rms:.3f} px" if rms is not None
                    else self.tr("{image}  left out").format(image=Path(image).name))
            item = QtWidgets.QListWidgetItem(text)
            item.setData(QtCore.Qt.UserRole, image)
            item.setFlags(item.flags() | QtCore.Qt.ItemIsUserCheckable)
            item.setCheckState(QtCore.Qt.Checked if rms is None else QtCore.Qt.Unchecked)
            if outlier:
                item.setForeground(QtCore.Qt.red)
            self.views.addItem(item)
        if self.views.count():
            self.views.setCurrentRow(0)

    def ticked(self) -> tuple[str, ...]:
        return tuple(self.views.item(i).data(QtCore.Qt.UserRole)
                     for i in range(self.views.count())
                     if self.views.item(i).checkState() == QtCore.Qt.Checked)

    def _calibrate_again(self) -> None:
        self.again.setEnabled(False)
        self.written.setText(self.tr("Calibrating again without {count} views…").format(
            count=len(self.ticked())))
        self.worker = JobWorker(_calibration(self.wizard().manifest(),
                                             self.wizard().distortion_model(), self.ticked()))
        self.worker.signals.finished.connect(self._recalibrated)
        self.worker.signals.failed.connect(self._failed)
        self.pool.start(self.worker)

    def _recalibrated(self, result) -> None:
        self.again.setEnabled(True)
        self.show_result(*result)

    def _failed(self, sentence: str) -> None:
        self.again.setEnabled(True)
        self.written.setText(sentence)
        self.wizard().log(self.tr("intrinsics: {sentence}").format(sentence=sentence))

    def _preview(self, row: int) -> None:
        """The view's image as taken, or undistorted by the calibration."""
        from core.detection.depth import display_copy
        from core.detection.images import read_image
        from core.detection.points import NotFound

        if row < 0 or self.imageset is None:
            return
        try:
            image = read_image(self.imageset.path_of(self.views.item(row).data(
                QtCore.Qt.UserRole)))
        except (OSError, NotFound):
            self.preview_image.clear()
            return
        if self.undistorted.isChecked():
            image = self.camera.undistort_image(image)
        self.preview_image.setImage(np.ascontiguousarray(display_copy(image)),
                                    autoLevels=False, levels=(0, 255))


class IntrinsicsWizard(RigWizard):
    def __init__(self, project: Path, pool: QtCore.QThreadPool, devices, log, parent=None,
                 camera: str | None = None):
        """`camera`: the one chosen at first (the rig's first when None)."""
        super().__init__(log, None, parent)
        self.setWindowTitle(self.tr("Camera intrinsics"))
        self.setPage(SOURCE, SourcePage(project, pool, devices, camera))
        self.setPage(LIVE, LivePage(project, devices))
        self.setPage(RUN, RunPage(pool))
        self.setPage(RESULTS, ResultsPage(project, pool))
        self.resize(900, 700)
        offer_export(self, project)

    def distortion_model(self) -> str:
        """The distortion model chosen on the first page ("standard", "radtan", ...)."""
        return self.page(SOURCE).model.currentData()

    def manifest(self) -> str:
        """The image set to calibrate: the one captured live, or the one chosen."""
        if self.page(SOURCE).live.isChecked():
            return str(self.page(LIVE).manifest)
        return str(chosen_path(self.page(SOURCE).path.text()))

    def done(self, result: int) -> None:
        """Closed either way: the live view stops (and any running work, as in every
        wizard)."""
        self.page(LIVE).view.stop()
        super().done(result)
