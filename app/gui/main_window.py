"""The main window: Stop all axes, the rig (simulated unless hardware is configured, and
always saying which), the project folder, the calibration chain with its wizards, the
results so far (and the raw file), the guide, and the log.

Settings (the project folder, the hardware configuration as YAML) are kept between
runs with QSettings. The rig's devices are opened once (`devices.rig_devices.connect`,
off the UI thread when the operator changes them) and handed to every wizard.
"""

from __future__ import annotations

import contextlib
import logging
from pathlib import Path

import yaml

from app.gui import i18n
from app.gui.chain_view import WIZARDS, ChainView, wizard_title
from app.gui.i18n import error_sentence
from app.gui.qt import QtCore, QtGui, QtWidgets
from app.gui.widgets import breakable_path
from app.gui.worker import JobWorker
from core.acquisition.hardware import HardwareConfig, hardware_from_document, simulated_hardware
from core.errors import InputError, RotvisError
from core.jobs import Progress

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
    """`simulated`: start on the simulated rig whatever the settings say. `rig`: the
    digital twin (`core.twin.rig.Rig`) that the simulated rig and the twin's cameras
    show (default: the built-in one)."""

    connection_tried = QtCore.Signal(bool)  # whether the hardware chosen is connected
    homed = QtCore.Signal(bool)  # whether homing the turntable succeeded
    motion_changed = QtCore.Signal(bool)  # from any thread: the rig stopped, or allowed

    def __init__(self, settings: QtCore.QSettings | None = None, simulated: bool = False,
                 rig=None):
        super().__init__()
        self.twin = rig
        self.settings = settings or QtCore.QSettings("rotvis", "rotvis")
        self.pool = QtCore.QThreadPool()
        self.devices = None
        self.stopped_on_close: list[str] = []  # what closing stopped, as sentences
        self.open_wizards: set = set()
        self.not_answering: str | None = None  # why the configured hardware is not in use
        self.resize(1180, 900)
        self.log_pane = LogPane()
        self._handler = _ToPane(self.log_pane)
        LOG.addHandler(self._handler)
        LOG.setLevel(logging.INFO)
        self.motion_changed.connect(self._show_motion)
        self._project = Path(self.settings.value("project",
                                                 str(Path.home() / "rotvis-project")))
        self._build()
        self._open_devices(simulated_hardware() if simulated else self.saved_hardware())
        self.set_project(self._project)  # its results, the chain of the rig's cameras
        LOG.info(self.tr("rotvis started on the simulated rig") if self.devices.simulated
                 else self.tr("rotvis started on {rig}").format(
                     rig=self.devices.config.describe()))

    def _build(self) -> None:
        """Every widget, menu and the toolbar, in the language installed now: called again
        when the language changes (the log, the project and the rig stay)."""
        self._built_in = self.tr("Rig")  # a word of the language the window is built in
        self.log_pane.setParent(None)  # kept across a rebuild
        for bar in self.findChildren(QtWidgets.QToolBar):
            self.removeToolBar(bar)
            bar.deleteLater()
        self._add_toolbar()

        rig = QtWidgets.QGroupBox(self.tr("Rig"))
        rig_layout = QtWidgets.QVBoxLayout(rig)
        self.rig_label = QtWidgets.QLabel()
        self.rig_label.setWordWrap(True)
        self.rig_label.setMinimumWidth(300)
        self.hardware_button = QtWidgets.QPushButton(self.tr("Hardware…"))
        self.hardware_button.clicked.connect(self.open_hardware)
        self.retry_button = QtWidgets.QPushButton(self.tr("Retry"))
        self.retry_button.setToolTip(self.tr("Connect the configured hardware again"))
        self.retry_button.clicked.connect(self.retry_hardware)
        self.retry_button.setVisible(False)
        self.rig_error = QtWidgets.QLabel()
        self.rig_error.setWordWrap(True)
        self.rig_error.setStyleSheet("color: #b00000;")
        self.motion_label = QtWidgets.QLabel(self.tr(
            "Every axis is stopped. Nothing moves until you allow motion again (or start "
            "a step in a wizard)."))
        self.motion_label.setWordWrap(True)
        self.motion_label.setStyleSheet("color: #b00000; font-weight: bold;")
        self.allow_button = QtWidgets.QPushButton(self.tr("Allow motion"))
        self.allow_button.clicked.connect(self.allow_motion)
        self.home_button = QtWidgets.QPushButton(self.tr("Home the turntable"))
        self.home_button.clicked.connect(self.home_turntable)
        rig_layout.addWidget(self.rig_label)
        rig_layout.addWidget(self.rig_error)
        rig_layout.addWidget(self.motion_label)
        buttons = QtWidgets.QHBoxLayout()
        buttons.addWidget(self.hardware_button)
        buttons.addWidget(self.retry_button)
        buttons.addWidget(self.home_button)
        buttons.addWidget(self.allow_button)
        buttons.addStretch(1)
        rig_layout.addLayout(buttons)

        project = QtWidgets.QGroupBox(self.tr("Project"))
        project_layout = QtWidgets.QHBoxLayout(project)
        self.project_label = QtWidgets.QLabel()
        self.project_label.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        self.project_label.setWordWrap(True)
        change = QtWidgets.QPushButton(self.tr("Change…"))
        change.clicked.connect(self._choose_project)
        project_layout.addWidget(self.project_label, 1)
        project_layout.addWidget(change)

        self.chain = ChainView(self)
        wizards = QtWidgets.QGroupBox(self.tr("Wizards"))
        wizards_layout = QtWidgets.QVBoxLayout(wizards)
        for wizard in WIZARDS:
            button = QtWidgets.QPushButton(wizard_title(wizard) + "…")
            button.clicked.connect(getattr(self, f"open_{wizard}"))
            wizards_layout.addWidget(button)
        wizards_layout.addStretch(1)

        self.results = QtWidgets.QPlainTextEdit()
        self.results.setReadOnly(True)
        # wrapped at the pane's width: a stale section's line (its reason and date) ran
        # some 300 px past it, cut off
        self.results.setLineWrapMode(QtWidgets.QPlainTextEdit.WidgetWidth)
        self.raw_button = QtWidgets.QPushButton(self.tr("Raw file…"))
        self.raw_button.setToolTip(self.tr("calibration.yaml as it is written"))
        self.raw_button.clicked.connect(self.show_raw_file)
        self.export_button = QtWidgets.QPushButton(self.tr("Export…"))
        self.export_button.clicked.connect(self.open_export)
        self.report_button = QtWidgets.QPushButton(self.tr("Report…"))
        self.report_button.clicked.connect(self.write_report)
        results_box = QtWidgets.QGroupBox(self.tr("Results so far"))
        results_layout = QtWidgets.QVBoxLayout(results_box)
        results_layout.addWidget(self.results)
        result_buttons = QtWidgets.QHBoxLayout()
        result_buttons.addStretch(1)
        for button in (self.raw_button, self.report_button, self.export_button):
            result_buttons.addWidget(button)
        results_layout.addLayout(result_buttons)

        left = QtWidgets.QWidget()
        left_layout = QtWidgets.QVBoxLayout(left)
        for box in (rig, project, wizards):
            left_layout.addWidget(box)
        right = QtWidgets.QSplitter(QtCore.Qt.Vertical)
        right.addWidget(self.chain)
        right.addWidget(results_box)
        right.setStretchFactor(1, 1)
        upper = QtWidgets.QSplitter()
        upper.addWidget(left)
        upper.addWidget(right)
        upper.setStretchFactor(1, 1)
        upper.setSizes([400, 700])
        log_box = QtWidgets.QGroupBox(self.tr("Log"))
        QtWidgets.QVBoxLayout(log_box).addWidget(self.log_pane)
        main = QtWidgets.QSplitter(QtCore.Qt.Vertical)
        main.addWidget(upper)
        main.addWidget(log_box)
        main.setStretchFactor(0, 3)
        main.setSizes([680, 150])
        self.setCentralWidget(main)
        self.menuBar().clear()
        self._add_menus()
        self.statusBar().clearMessage()
        if self.devices is not None:
            self._use(self.devices)
            self._show_motion(self.devices.motion_stopped)
        else:
            self._show_motion(False)

    def changeEvent(self, event: QtCore.QEvent) -> None:
        """A translator installed or removed: the window in the new language."""
        if event.type() == QtCore.QEvent.LanguageChange and hasattr(self, "chain"):
            self._speak_language()
        super().changeEvent(event)

    def _speak_language(self) -> None:
        """Rebuild the window if the installed translation words it otherwise than it is
        built (once however many translators came and went)."""
        if self.tr("Rig") == self._built_in:
            return
        self._build()
        self.project_label.setText(str(self.project))
        self.show_results()

    def _add_toolbar(self) -> None:
        """Stop all axes (red, Ctrl+. in every window of the application) and Help."""
        from app.gui.stopping import SHORTCUT

        bar = self.addToolBar(self.tr("Motion"))
        bar.setObjectName("motion")
        bar.setMovable(False)
        if hasattr(self, "stop_action"):  # a rebuild: one Ctrl+. only, or Qt takes none
            self.stop_action.setShortcut(QtGui.QKeySequence())
            self.stop_action.deleteLater()
        self.stop_action = QtGui.QAction(self.tr("Stop all axes"), self)
        self.stop_action.setShortcut(QtGui.QKeySequence(SHORTCUT))
        self.stop_action.setShortcutContext(QtCore.Qt.ApplicationShortcut)
        self.stop_action.setToolTip(self.tr("Halt every axis of the rig now ({shortcut}, in "
                                            "every window)").format(
            shortcut=QtGui.QKeySequence(SHORTCUT).toString(QtGui.QKeySequence.NativeText)))
        self.stop_action.triggered.connect(self.stop_all_axes)
        bar.addAction(self.stop_action)
        bar.widgetForAction(self.stop_action).setStyleSheet(
            "QToolButton { background: #c0392b; color: white; font-weight: bold; "
            "padding: 4px 14px; border-radius: 3px; }")
        bar.addSeparator()
        help_action = bar.addAction(self.tr("Guide"))
        help_action.triggered.connect(self.show_guide)

    # --- the rig -----------------------------------------------------------------------

    def saved_hardware(self) -> HardwareConfig:
        """The configuration kept in the settings; the simulated rig if none (or if it no
        longer reads, which the log says)."""
        text = self.settings.value("hardware", "")
        if not text:
            return simulated_hardware()
        try:
            return hardware_from_document(yaml.safe_load(text), "the saved hardware")
        except (InputError, yaml.YAMLError) as exc:
            LOG.warning(self.tr("the saved hardware configuration does not read ({reason}); "
                                "on the simulated rig").format(reason=error_sentence(exc)))
            return simulated_hardware()

    def _open_devices(self, config: HardwareConfig) -> None:
        """Connect at start. Configured hardware that does not answer leaves the
        application on the simulated rig, saying so under the rig, with Retry."""
        from devices.rig_devices import connect

        self._configured = config
        try:
            self._use(connect(config, self.twin))
        except RotvisError as exc:
            LOG.warning(self.tr("the configured hardware did not answer ({reason}); on the "
                                "simulated rig until it is connected").format(
                                    reason=error_sentence(exc)))
            self.not_answering = error_sentence(exc)
            self._use(connect(simulated_hardware(), self.twin))

    def _use(self, devices) -> None:
        if self.devices is not None and self.devices is not devices:
            self.devices.close()
        new = devices is not self.devices
        if new:
            devices.on_motion_changed(self.motion_changed.emit)
            LOG.info(self.tr("rig: {devices}").format(devices=devices.config.describe()))
        self.devices = devices
        if new:
            self._keep_rig_state()
        simulated = devices.simulated
        self.setWindowTitle(self.tr("rotvis — simulated rig") if simulated
                            else self.tr("rotvis — {rig}").format(
                                rig=devices.config.turntable.driver))
        if simulated and self.not_answering:
            text = self.tr("The configured hardware did not answer: {reason}. On the "
                           "simulated rig (the digital twin) until it is connected; "
                           "everything taken with it is marked simulated.").format(
                reason=breakable_path(self.not_answering))
        elif simulated:
            text = self.tr("Simulated rig: the digital twin (no hardware configured). "
                           "Everything taken with it is marked simulated.")
        else:
            text = self.tr("Connected: {devices}").format(devices=devices.config.describe())
        self.rig_label.setText(text)
        self.rig_label.setStyleSheet("color: #a04000; font-weight: bold;" if simulated
                                     else "color: #206020; font-weight: bold;")
        self.retry_button.setVisible(bool(simulated and self.not_answering))

    def retry_hardware(self) -> None:
        """Connect the configured hardware that did not answer at start, again."""
        self.connect_hardware(self._configured)

    def stop_all_axes(self) -> None:
        """Halt every axis of the rig now (the toolbar's Stop, Ctrl+. in any window): the
        move under way ends where the axes stand, the frames taken are kept, and nothing
        moves until motion is allowed again."""
        from app.gui.stopping import stop_rig

        stop_rig(self.devices)
        self.statusBar().showMessage(self.tr("Stop: every axis halted."))

    def allow_motion(self) -> None:
        self.devices.allow_motion()
        LOG.info(self.tr("motion allowed again by the operator"))

    def _show_motion(self, stopped: bool) -> None:
        self.motion_label.setVisible(stopped)
        self.allow_button.setVisible(stopped)

    def open_hardware(self):
        """The hardware dialog; the chosen rig is connected off the UI thread."""
        from app.gui.hardware_dialog import HardwareDialog

        dialog = HardwareDialog(self.devices.config, self)
        dialog.accepted.connect(lambda: self.connect_hardware(dialog.config))
        dialog.show()
        return dialog

    def connect_hardware(self, config: HardwareConfig) -> None:
        """Open `config`'s devices in place of the rig's, unless a wizard is using those."""
        from devices.rig_devices import connect

        if self.open_wizards:
            self._not_connected(self.tr("a wizard is using the rig: close it first"))
            return

        def job():
            yield Progress("connecting", 0, 1)
            return connect(config, self.twin)

        self.hardware_button.setEnabled(False)
        self.rig_label.setText(self.tr("Connecting…"))
        self._connecting = JobWorker(job)
        self._connecting.signals.finished.connect(lambda devices: self._connected(devices))
        self._connecting.signals.failed.connect(self._not_connected)
        self.pool.start(self._connecting)

    def home_turntable(self) -> None:
        """Reference every turntable axis (controllers refuse moves before), off the UI
        thread; the result in the log, a failure under the rig."""
        turntable, axes = self.devices.turntable, list(self.devices.turntable_axes.values())

        def job():
            for done, axis in enumerate(axes):
                yield Progress("homing", done, len(axes))
                turntable.home(axis)
            return axes

        self.home_button.setEnabled(False)
        self.devices.allow_motion()  # the operator asked for this motion
        self._homing = JobWorker(job)
        self._homing.signals.finished.connect(self._homed)
        self._homing.signals.failed.connect(self._not_homed)
        self.pool.start(self._homing)

    def _homed(self, axes) -> None:
        self.home_button.setEnabled(True)
        self.rig_error.clear()
        LOG.info(self.tr("turntable homed (axes {axes})").format(axes=", ".join(axes)))
        self.homed.emit(True)

    def _not_homed(self, sentence: str) -> None:
        self.home_button.setEnabled(True)
        self.rig_error.setText(self.tr("Not homed: {reason}").format(
            reason=breakable_path(sentence)))
        LOG.warning(self.tr("not homed: {reason}").format(reason=sentence))
        self.homed.emit(False)

    def _connected(self, devices) -> None:
        self.hardware_button.setEnabled(True)
        self.settings.setValue("hardware", yaml.safe_dump(devices.config.to_document()))
        self.rig_error.clear()
        self.not_answering = None
        self._configured = devices.config
        self._use(devices)
        self._show_motion(devices.motion_stopped)
        self.show_results()  # the chain of this rig's cameras
        self.connection_tried.emit(True)

    def _not_connected(self, sentence: str) -> None:
        """The rig in use stays; the reason is shown under it and logged."""
        self.hardware_button.setEnabled(True)
        self._use(self.devices)
        self.rig_error.setText(self.tr("Not connected: {reason}").format(
            reason=breakable_path(sentence)))
        LOG.warning(self.tr("not connected: {reason}").format(reason=sentence))
        self.connection_tried.emit(False)

    # --- the project -------------------------------------------------------------------

    @property
    def project(self) -> Path:
        return self._project

    def set_project(self, folder: Path) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        self._project = folder
        self.settings.setValue("project", str(folder))
        self.project_label.setText(str(folder))
        self._keep_rig_state()
        self.show_results()

    def _keep_rig_state(self) -> None:
        """The simulated rig's axes kept with the project (`RigDevices.keep_state_in`):
        put back where they were left in it. Where they cannot be, what depends on the
        main camera's place (on the twin's stage) is marked stale, saying why."""
        from core.project import Project, place_not_restored

        self._project.mkdir(parents=True, exist_ok=True)
        problem = self.devices.keep_state_in(self._project)
        if problem is None:
            return
        LOG.warning(self.tr("the simulated rig's axes could not be restored: "
                            "{reason}").format(reason=error_sentence(problem)))
        with contextlib.suppress(RotvisError):  # nothing of the main camera to mark
            Project(self._project).calibration_file.record_camera_moved(
                "main", place_not_restored("main", str(problem)))

    def _choose_project(self) -> None:
        folder = QtWidgets.QFileDialog.getExistingDirectory(self, self.tr("Project folder"),
                                                            str(self.project))
        if folder:
            self.set_project(Path(folder))

    def show_results(self) -> None:
        """Every section of the project's calibration as the command line prints it: its
        figures with their one-sigma, and its state (stale, simulated) where that asks for
        attention; or the one sentence that says why it does not read. While
        calibration.yaml is not a rotvis calibration, the results are those of the file
        beside it (`core.project.CalibrationFile.in_use`), and the first line says so."""
        from core.calibration.document import Calibration
        from core.pipeline.registry import STEPS
        from core.project import Project
        from core.reporting.text import summary_lines

        project = Project(self.project)
        try:
            in_use = project.calibration_file.in_use()
        except RotvisError as exc:
            self.results.setPlainText(self.tr("calibration.yaml does not read: {reason}. It "
                                              "is left as it is.").format(
                reason=error_sentence(exc)))
            self.chain.show_chain(Calibration(), self._cameras(), broken=True)
            self._results_written(False, readable=project.calibration_file.path.exists())
            return
        calibration, lines = in_use.calibration, []
        if in_use.refused is not None:
            lines += [self.tr("calibration.yaml is not a rotvis calibration file ({reason}): "
                              "it is left as it is, and the results are read from and "
                              "written to {file}.").format(
                reason=error_sentence(in_use.refused), file=in_use.path.name), ""]
        self.chain.show_chain(calibration, self._cameras())
        if calibration.is_empty:
            lines.append(self.tr("Nothing calibrated in this project yet."))
            self.results.setPlainText("\n".join(lines))
            self._results_written(False)
            return
        for step in STEPS:
            for summary in step.summarize(calibration, None):
                lines += summary_lines(summary, i18n.translated) + [""]
        self.results.setPlainText("\n".join(lines))
        self._results_written(True)

    def _cameras(self) -> list[str]:
        """The rig's cameras, the main camera first (for the chain's intrinsics)."""
        names = list(self.devices.config.cameras) if self.devices is not None else ["main"]
        return sorted(names, key=lambda name: (name != "main", name))

    def _results_written(self, written: bool, readable: bool | None = None) -> None:
        """The report and the export (buttons and menu entries alike) only with results;
        the raw file whenever there is one. A failure said before is no longer news."""
        for control in (self.export_button, self.report_button, self.export_action,
                        self.report_action):
            control.setEnabled(written)
        self.raw_button.setEnabled(written if readable is None else readable)
        if written:
            self.statusBar().clearMessage()

    def _calibration_source(self) -> Path:
        """The file the project's results are read from (`core.project.CalibrationFile.
        in_use`: calibration.yaml, or the file beside it while that is not a rotvis
        calibration); calibration.yaml itself while nothing was written beside it, so that
        what reads it says why it does not read."""
        from core.project import Project

        calibration_file = Project(self.project).calibration_file
        in_use = calibration_file.in_use().path
        return in_use if in_use.exists() else calibration_file.path

    def show_raw_file(self):
        """The project's calibration file as it is written (calibration.yaml, or the file
        in use beside it), read-only, in a window of its own."""
        path = self._calibration_source()
        dialog = QtWidgets.QDialog(self)
        dialog.setWindowTitle(str(path))
        text = QtWidgets.QPlainTextEdit()
        text.setReadOnly(True)
        text.setLineWrapMode(QtWidgets.QPlainTextEdit.NoWrap)
        text.setFont(QtGui.QFontDatabase.systemFont(QtGui.QFontDatabase.FixedFont))
        try:
            text.setPlainText(path.read_text(encoding="utf-8", errors="replace"))
        except OSError as exc:
            text.setPlainText(self.tr("{file} does not read: {reason}").format(
                file=path, reason=exc.strerror or exc))
        QtWidgets.QVBoxLayout(dialog).addWidget(text)
        dialog.resize(720, 640)
        dialog.show()
        return dialog

    def camera_moved(self) -> None:
        """The operator says the main camera was moved on its stage: what depends on where
        it stands (the registration, the axes in its frame, the offset, the positions)
        becomes stale in calibration.yaml, once the operator has said Yes to the question
        that names it (no question when nothing would become stale)."""
        from app.gui.widgets import ask_to_make_stale
        from core.project import Project, moved_as_said

        calibration_file, because = Project(self.project).calibration_file, moved_as_said("main")
        if not ask_to_make_stale(self, calibration_file.staled_by_camera_moved("main",
                                                                               because)):
            return
        try:
            calibration_file.record_camera_moved("main", because)
        except RotvisError as exc:
            self.statusBar().showMessage(self.tr("Not marked: {reason}").format(
                reason=error_sentence(exc)))
            return
        LOG.info(self.tr("the main camera was moved: the results that depend on its place "
                         "are stale"))
        self.show_results()

    def write_report(self, open_it: bool = True) -> Path | None:
        """The project's calibration as an HTML report (as `rotvis report`), beside it;
        shown in the browser unless `open_it` is False. None if it could not be written."""
        from core.calibration.document import load_calibration
        from core.reporting.report import write_calibration_report

        output = self.project / "report.html"
        source = self._calibration_source()
        try:
            write_calibration_report(output, load_calibration(source), str(source))
        except RotvisError as exc:
            LOG.warning(self.tr("report not written: {reason}").format(reason=error_sentence(exc)))
            self.statusBar().showMessage(self.tr("Report not written: {reason}").format(
                reason=error_sentence(exc)))
            return None
        LOG.info(self.tr("report written to {file}").format(file=output))
        self.statusBar().showMessage(self.tr("Report written to {file}").format(file=output))
        if open_it:
            QtGui.QDesktopServices.openUrl(QtCore.QUrl.fromLocalFile(str(output)))
        return output

    # --- menus and settings ------------------------------------------------------------

    def _add_menus(self) -> None:
        bar = self.menuBar()
        project = bar.addMenu(self.tr("&Project"))
        project.addAction(self.tr("Change the folder…"), self._choose_project)
        self.report_action = project.addAction(self.tr("Write the report"), self.write_report)
        self.export_action = project.addAction(self.tr("Export…"), self.open_export)
        project.addAction(self.tr("The raw calibration file…"), self.show_raw_file)
        project.addAction(self.tr("The main camera was moved…"), self.camera_moved)
        project.addSeparator()
        project.addAction(self.tr("Quit"), self.close)
        rig = bar.addMenu(self.tr("&Rig"))
        rig.addAction(self.stop_action)
        rig.addAction(self.tr("Allow motion"), self.allow_motion)
        rig.addSeparator()
        rig.addAction(self.tr("Hardware…"), self.open_hardware)
        rig.addAction(self.tr("Home the turntable"), self.home_turntable)
        rig.addAction(self.tr("Show a target on a screen…"), self.open_target_screen)
        language = bar.addMenu(self.tr("&Language"))
        group = QtGui.QActionGroup(self)
        saved = self.settings.value(i18n.SETTING_KEY, "")
        for code, name in [("", self.tr("As the system")), *i18n.LANGUAGES.items()]:
            action = language.addAction(name)
            action.setCheckable(True)
            action.setChecked(code == saved)
            action.setData(code)
            group.addAction(action)
        group.triggered.connect(lambda action: self.choose_language(action.data()))
        guide = bar.addMenu(self.tr("&Help"))
        guide.addAction(self.tr("The calibration, step by step"), self.show_guide)
        guide.addAction(self.tr("About rotvis"), self.show_about)

    def choose_language(self, code: str) -> None:
        """Keep the language chosen ("" for the system's) and speak it at once: this
        window is rebuilt in it (the log, the project and the rig stay); wizards open
        now keep theirs, those opened from now on speak it."""
        i18n.save_language(self.settings, code or None)
        chosen = i18n.choose_language(self.settings)
        i18n.install_translators(chosen)
        self._speak_language()
        LOG.info(self.tr("language: {language}").format(language=i18n.LANGUAGES[chosen]))
        if self.open_wizards:
            self.statusBar().showMessage(self.tr(
                "Language: {language}. The wizards open now keep theirs.").format(
                language=i18n.LANGUAGES[chosen]))

    def show_guide(self):
        """The short guide of the whole calibration, in the language of the window."""
        from app.gui.guide import GuideDialog

        dialog = GuideDialog(self)
        dialog.show()
        return dialog

    def show_about(self) -> None:
        from core import __version__

        QtWidgets.QMessageBox.about(self, self.tr("About rotvis"), self.tr(
            "rotvis {version}: calibration of rotating vision measurement systems.").format(
            version=__version__))

    def open_target_screen(self):
        """A target shown full-screen on a chosen monitor, and its manifest entry."""
        from app.gui.target_screen import ScreenTargetDialog

        dialog = ScreenTargetDialog(self)
        dialog.show()
        return dialog

    def open_export(self):
        """The export dialog for the project's calibration (OpenCV, ROS, URDF, Kalibr)."""
        from app.gui.export_dialog import ExportDialog

        dialog = ExportDialog(self._calibration_source(), self)
        dialog.show()
        return dialog

    # --- wizards -----------------------------------------------------------------------

    def _shown(self, wizard):
        """Show a wizard; the results pane follows whatever it writes. While it is open,
        the rig's devices it was given stay connected."""
        wizard.written.connect(lambda _: self.show_results())
        self.open_wizards.add(wizard)
        wizard.finished.connect(lambda _: self.open_wizards.discard(wizard))
        wizard.show()
        return wizard

    def open_intrinsics(self, *, camera: str | None = None):
        """The intrinsics wizard, on `camera` (one of the rig's) when given."""
        from app.gui.wizards.intrinsics import IntrinsicsWizard

        return self._shown(IntrinsicsWizard(self.project, self.pool, self.devices, LOG.info,
                                            self, camera=camera))

    def open_axes(self):
        from app.gui.wizards.axes import AxesWizard

        return self._shown(AxesWizard(self.project, self.pool, self.devices, LOG.info,
                                      self))

    def open_offset(self):
        from app.gui.wizards.offset import OffsetWizard

        return self._shown(OffsetWizard(self.project, self.pool, self.devices, LOG.info, self))

    def open_localize(self):
        from app.gui.wizards.localize import LocalizeWizard

        return self._shown(LocalizeWizard(self.project, self.pool, self.devices, LOG.info,
                                          self))

    def closeEvent(self, event: QtGui.QCloseEvent) -> None:
        """The rig stopped first if anything moves it (`stopped_on_close` says where it
        stood), then the jobs given five seconds to end, then the devices closed."""
        stopped = self.devices.stop_before_closing(self.pool.activeThreadCount() > 0)
        for sentence in stopped:
            LOG.warning(i18n.translated(sentence))
        self.stopped_on_close += stopped
        LOG.removeHandler(self._handler)
        self.pool.waitForDone(5000)
        self.devices.close()
        super().closeEvent(event)
