"""A wizard page that runs one `core` job: one progress bar for the whole job (from 0 to
100 % once, across its stages: `core.jobs.Progress.fraction`), a status line naming the
stage, and Cancel (Stop on a page whose job moves the rig: every axis halted at once, the
job cancelled, the frames taken kept, and how many said).

The page is complete once the job has returned (`result`) and then moves on; a failure
or a cancel shows as one sentence, which the wizard's log receives too. It is a commit
page: once its result is written, Back does not lead to it again (Next would compute
and write everything again).
"""

from __future__ import annotations

from pathlib import Path

from app.gui.qt import QtCore, QtWidgets
from app.gui.stopping import StopButton
from app.gui.worker import JobWorker, stopped_sentence
from core.jobs import Progress

BAR_STEPS = 1000  # a job's bar counts its fraction done in thousandths

# The stages core's jobs report (core.jobs.Progress.stage), for the translation files:
# a stage not listed here (or not translated) shows as core words it.
STAGES = (QtCore.QT_TRANSLATE_NOOP("Progress", "detecting"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "detecting targets"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "detecting the targets"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "detecting the offset board"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "detecting the rig's boards"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "detecting the turntable's board"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "rendering"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "acquiring"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "planning"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "turning"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "measuring the offset"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "fitting the rig"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "fitting the axes"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "fitting the axis"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "the joint adjustment"),
          QtCore.QT_TRANSLATE_NOOP("Progress", "locating"))


def progress_text(stage: str, done: int, total: int) -> str:
    """A job's progress in the window's language: "step 2 of 4 · detecting: 12 of 61"
    for a batch's step (`core.pipeline.batch.step_stage`), else "detecting: 12 of 61"."""
    from core.pipeline.batch import split_step_stage

    translate = QtCore.QCoreApplication.translate
    step = split_step_stage(stage)
    words = step[2] if step else stage
    camera = words.removeprefix("calibrating ") if words.startswith("calibrating ") else None
    shown = (translate("Progress", "calibrating {camera}").format(camera=camera)
             if camera is not None else translate("Progress", words))
    if step is None:
        return translate("Progress", "{stage}: {done} of {total}").format(
            stage=shown, done=done, total=total)
    return translate("Progress", "step {number} of {count} · {stage}: {done} of {total}").format(
        number=step[0], count=step[1], stage=shown, done=done, total=total)


def frames_in(folder: Path) -> int:
    """How many frames the image set in `folder` lists (0 when there is none)."""
    from core.errors import RotvisError
    from core.formats.imageset import load_imageset

    try:
        return len(load_imageset(folder / "imageset.yaml").frames)
    except (RotvisError, OSError):
        return 0


class JobPage(QtWidgets.QWizardPage):
    """`rig`: the rig's devices when the page's job moves them (a Stop in place of
    Cancel; starting the job allows motion again after a Stop). A page whose job takes
    images sets `folder`, the image set it takes them into, and `planned`, how many it
    plans there: a job that ends before its end says how many are kept where."""

    def __init__(self, pool: QtCore.QThreadPool, title: str, subtitle: str, log_name: str,
                 rig=None):
        super().__init__()
        self.pool, self.log_name, self.rig = pool, log_name, rig
        self.setTitle(title)
        self.setSubTitle(subtitle)
        self.setCommitPage(True)
        self.bar = QtWidgets.QProgressBar()
        self.bar.setRange(0, BAR_STEPS)
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        self.kept = QtWidgets.QLabel()  # the frames a job ended part way leaves
        self.kept.setWordWrap(True)
        if rig is None:
            self.cancel_button = QtWidgets.QPushButton(self.tr("Cancel"))
        else:
            self.cancel_button = StopButton(rig)
        self.cancel_button.clicked.connect(self.cancel)
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.bar)
        layout.addWidget(self.status)
        layout.addWidget(self.kept)
        layout.addWidget(self.cancel_button, 0, QtCore.Qt.AlignLeft)
        layout.addStretch(1)
        self.worker = None
        self.result = None
        self.folder: Path | None = None
        self.planned = 0

    def start(self, make_job) -> None:
        """Run `make_job()` (a generator function's call) on the pool."""
        self.result = None
        self.completeChanged.emit()
        self.bar.setValue(0)
        self.kept.clear()
        self.status.setText(self.tr("Starting…"))
        self.cancel_button.setEnabled(True)
        if self.rig is not None:  # the operator asked for this job: the rig may move
            self.rig.allow_motion()
        self.worker = JobWorker(make_job)
        self.worker.signals.progress.connect(self._progress)
        self.worker.signals.finished.connect(self._finished)
        self.worker.signals.failed.connect(self._stopped)
        self.worker.signals.cancelled.connect(lambda: self._stopped(
            self.tr("Cancelled.") if self.rig is None else stopped_sentence()))
        self.pool.start(self.worker)

    def _progress(self, progress: Progress) -> None:
        """The whole job's fraction on the bar, the stage's own count beside it."""
        self.bar.setValue(round(progress.fraction * BAR_STEPS))
        self.status.setText(progress_text(progress.stage, progress.done, progress.total))

    def _finished(self, result) -> None:
        self.result = result
        self.bar.setValue(BAR_STEPS)  # done, whether or not its last stage said so
        self.cancel_button.setEnabled(False)
        self.status.setText(self.tr("Done."))
        self.completeChanged.emit()
        self.wizard().next()

    def _stopped(self, sentence: str) -> None:
        self.cancel_button.setEnabled(False)
        self.status.setText(sentence)
        self.wizard().log(self.tr("{name}: {sentence}").format(name=self.log_name,
                                                               sentence=sentence))
        taken = frames_in(self.folder) if self.folder is not None else 0
        if taken:
            self.kept.setText(self.tr(
                "{taken} of {planned} frames taken are kept in {folder}; the same procedure "
                "started again takes only the rest.").format(
                taken=taken, planned=self.planned, folder=self.folder))
        self.layout().activate()  # the wrapped sentences take their height now

    def cancel(self) -> None:
        if self.worker is not None and self.worker.active:
            self.worker.cancel()
            self.cancel_button.setEnabled(False)
            self.status.setText(self.tr("Stopping…"))

    def isComplete(self) -> bool:
        return self.result is not None
