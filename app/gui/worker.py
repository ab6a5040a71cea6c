"""Run a `core` job (a generator of `Progress`) off the UI thread.

Only Qt signals cross from the worker into the window: progress, the result, a
failure as one plain sentence (the trace goes to the log), or that it was cancelled.
Cancel is checked between two of the job's steps.
"""

from __future__ import annotations

import logging
import threading
import traceback
from collections.abc import Callable

from app.gui.qt import QtCore
from core.errors import Cancelled, RotvisError, StaleInput, Stopped
from core.jobs import run_job

LOG = logging.getLogger("rotvis.gui")


class JobSignals(QtCore.QObject):
    progress = QtCore.Signal(object)  # core.jobs.Progress
    finished = QtCore.Signal(object)
    failed = QtCore.Signal(str)
    cancelled = QtCore.Signal()


class JobWorker(QtCore.QRunnable):
    """`make_job()` builds the generator in the worker thread and runs it there.
    `keeps_frames`: whether the job keeps the frames it takes (a Stop says so then)."""

    def __init__(self, make_job: Callable, keeps_frames: bool = True):
        super().__init__()
        self.make_job, self.keeps_frames = make_job, keeps_frames
        self.signals = JobSignals()
        self._cancel = threading.Event()
        self._ended = threading.Event()
        self.setAutoDelete(False)  # the window keeps it until its signals are handled

    def cancel(self) -> None:
        self._cancel.set()

    @property
    def cancelled(self) -> bool:
        """Whether `cancel` was called (the job ends at its next step)."""
        return self._cancel.is_set()

    @property
    def active(self) -> bool:
        """Whether the job is still to run or running (not yet ended either way)."""
        return not self._ended.is_set()

    def run(self) -> None:
        try:
            self._run()
        finally:
            self._ended.set()

    def _run(self) -> None:
        try:
            result = run_job(self.make_job(), self.signals.progress.emit, lambda: self.cancelled)
        except Stopped:
            self.signals.failed.emit(stopped_sentence(self.keeps_frames))
        except Cancelled:
            self.signals.cancelled.emit()
        except StaleInput as exc:  # what is stale, and which wizard takes it again
            from app.gui.widgets import stale_sentence

            self.signals.failed.emit(stale_sentence(exc))
        except RotvisError as exc:  # bad input, a device, too little data: its own words
            from app.gui.i18n import error_sentence

            _log_notes(exc)
            self.signals.failed.emit(error_sentence(exc))
        except Exception as exc:  # a defect: one sentence on screen, the trace in the log
            LOG.error("internal error:\n%s", traceback.format_exc())
            _log_notes(exc)
            self.signals.failed.emit(QtCore.QCoreApplication.translate(
                "JobWorker", "An internal error stopped the work ({error}); the log has the "
                "details.").format(error=exc))
        else:
            self.signals.finished.emit(result)


def stopped_sentence(keeps_frames: bool = True) -> str:
    """What a job that moves the rig says when the operator's Stop ended it; that the
    frames taken are kept only of a job that keeps them (`keeps_frames`)."""
    translate = QtCore.QCoreApplication.translate
    if not keeps_frames:  # the alignment measures its frames as it takes them
        return translate("JobWorker", "Stopped: every axis was halted where it stood.")
    return translate("JobWorker", "Stopped: every axis was halted where it stood; the frames "
                     "taken are kept.")


def _log_notes(error: BaseException) -> None:
    """What the job did on its way out, in the log: the axes a move left in motion,
    halted, or why they could not be (`core.acquisition.motion.halted_if_left`)."""
    from app.gui.i18n import translated

    for note in getattr(error, "__notes__", ()):
        LOG.warning(translated(note))
